#!/usr/bin/env bash
# Build every template, `check` the thesis template, make the two-lobe
# closed pair and one spur, internal and bevel gear with two ackerforge
# binaries, and compare every file they write byte for byte (output-directory
# paths in stdout normalised).
# Usage: tools/compare-outputs.sh OLD_BINARY NEW_BINARY [WORKDIR]
set -uo pipefail
old=$(realpath "$1"); new=$(realpath "$2"); work=${3:-$(mktemp -d)}
cd "$(dirname "$0")/.."
run() {
    local bin=$1 out=$2
    rm -rf "$out"; mkdir -p "$out"
    for t in templates/*.toml; do
        n=$(basename "$t" .toml)
        "$bin" build "$t" --out "$out/$n" > "$out/$n.stdout" 2>&1
        echo "$n exit $?" >> "$out/exits"
    done
    "$bin" check templates/terrain-vehicle.toml --json > "$out/check.json" 2>&1
    echo "check exit $?" >> "$out/exits"
    "$bin" check templates/terrain-vehicle.toml --report "$out/check-report.json" \
        --junit "$out/check-junit.xml" > "$out/check.stdout" 2>&1
    echo "check --report exit $?" >> "$out/exits"
    "$bin" closed-pair --law "phi - 0.08*sin(2*phi)" --teeth 24 --out "$out/closed-pair" \
        > "$out/closed-pair.stdout" 2>&1
    echo "closed-pair exit $?" >> "$out/exits"
    for g in "spur --module 1.5 --teeth 90 --face-width 20 --bore 20 --profile-shift 0.2" \
             "internal --module 1.25 --teeth 90 --face-width 20 --mate-teeth 18" \
             "bevel --module 2 --teeth 16 --mate-teeth 40 --face-width 12"; do
        k=${g%% *}
        "$bin" gear $g --out "$out/gear-$k" > "$out/gear-$k.stdout" 2>&1
        echo "gear $k exit $?" >> "$out/exits"
    done
    sed -i "s|$out|OUT|g" "$out"/*.stdout "$out"/check.json "$out"/check-report.json 2>/dev/null
    sed -i "s|\"output_dir\": \"[^\"]*\"|\"output_dir\": \"OUT\"|" "$out"/closed-pair/report.json 2>/dev/null
}
run "$old" "$work/old"
run "$new" "$work/new"
if diff -r "$work/old" "$work/new" > "$work/diff.txt"; then
    echo "identical: $(find "$work/new" -type f | wc -l) files"
else
    echo "DIFFERENT ($(grep -c '^diff\|^Only' "$work/diff.txt") files), see $work/diff.txt"
    exit 1
fi
