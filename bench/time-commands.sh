#!/usr/bin/env bash
# Whole-process timing of the `closed-pair`, `build`, `check`, `gear spur`
# and `gear bevel` jobs of
# docs/performance.md with two ackerforge binaries side by side: three
# runs each, alternating, wall and user seconds, medians and the ratio
# OLD / NEW. Prints the load average too (the machine is shared).
# Usage: bench/time-commands.sh OLD_BINARY NEW_BINARY
set -euo pipefail
old=$(realpath "$1"); new=$(realpath "$2")
cd "$(dirname "$0")/.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
median() { sort -n | sed -n 2p; }
job() {
    local name=$1; shift
    for i in 1 2 3; do
        for which in old new; do
            local bin=$old; [ "$which" = new ] && bin=$new
            local args=("$@")
            args=("${args[@]//OUT/$work/out-$which}")
            rm -rf "$work/out-$which"
            /usr/bin/time -f "%e %U" -o "$work/$which.$i" "$bin" "${args[@]}" > /dev/null 2>&1 || true
        done
    done
    local ow nw ou nu
    ow=$(cat "$work"/old.{1,2,3} | awk '{print $1}' | median)
    nw=$(cat "$work"/new.{1,2,3} | awk '{print $1}' | median)
    ou=$(cat "$work"/old.{1,2,3} | awk '{print $2}' | median)
    nu=$(cat "$work"/new.{1,2,3} | awk '{print $2}' | median)
    printf '%-12s old wall %6.2f s user %6.2f s | new wall %6.2f s user %6.2f s | ratio wall %.2f user %.2f\n' \
        "$name" "$ow" "$ou" "$nw" "$nu" "$(echo "$ow / $nw" | bc -l)" "$(echo "$ou / $nu" | bc -l)"
}
job closed-pair closed-pair --law "phi-0.08*sin(2*phi)" --teeth 24 --module 1.5 --out OUT
job build build templates/terrain-vehicle.toml --out OUT
job check check templates/terrain-vehicle.toml
job gear-spur gear spur --module 1.5 --teeth 90 --face-width 20 --out OUT
job gear-bevel gear bevel --module 3 --teeth 18 --mate-teeth 27 --out OUT
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
