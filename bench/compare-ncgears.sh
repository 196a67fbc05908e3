#!/usr/bin/env bash
# Times ackerforge and ncgears 0.3.1 (PyPI) on the same closed two-lobe
# pair, psi = phi - 0.08 sin(2 phi), 24 teeth, module 1.5, on this machine,
# and prints each tool's own transmission-error figure.
set -euo pipefail
cd "$(dirname "$0")/.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 -m venv "$work/venv"
"$work/venv/bin/pip" install --quiet "ncgears==0.3.1"
cargo build --release --quiet
law="phi - 0.08*sin(2*phi)"

start=$(date +%s.%N)
./target/release/ackerforge closed-pair --law "$law" --teeth 24 --module 1.5 --out "$work/ackerforge" --json > "$work/ackerforge.json"
end=$(date +%s.%N)
echo "ackerforge: $(echo "$end - $start" | bc) s wall"
python3 - "$work/ackerforge.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
print("  centre distance %.6f mm, transmission error %.2e / %.2e deg (drive / coast side), free play %.4f..%.4f deg"
      % (r["center_distance_mm"], *r["transmission_error_deg"], *r["free_play_deg"]))
PY

cd "$work"
start=$(date +%s.%N)
"$work/venv/bin/ncgears" "$law" --teeth 24 --module 1.5 --name two_lobe > ncgears.log 2>&1
end=$(date +%s.%N)
echo "ncgears 0.3.1: $(echo "$end - $start" | bc) s wall"
"$work/venv/bin/python" - <<'PY'
import json, glob
for path in glob.glob("out/two_lobe/metadata.json"):
    m = json.load(open(path))
    def find(d, key):
        if isinstance(d, dict):
            for k, v in d.items():
                if key in k:
                    yield k, v
                yield from find(v, key)
    for k, v in find(m, "transmission_error"):
        if not isinstance(v, (dict, list)):
            note = " (= %.3g deg if radians)" % (v * 57.29577951308232) if isinstance(v, float) else ""
            print("  %s = %s%s" % (k, v, note))
    for k, v in find(m, "center_distance"):
        if not isinstance(v, (dict, list)):
            print("  %s = %s" % (k, v))
PY
