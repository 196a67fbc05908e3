#!/usr/bin/env bash
# Times ackerforge against ncgears 0.3.1 and bd_warehouse (PyPI, in a
# throw-away venv) on the same jobs in one run, the tools' runs alternating,
# 3 runs each, whole process, wall time; prints medians, ratios and each
# tool's own quality figure.
#   closed pair: psi = phi - 0.08 sin(2 phi), 24 teeth, module 1.5
#     (ackerforge closed-pair vs ncgears): centre distance, transmission error
#   spur gear: z 90, m 1.5, alpha 20 deg, root fillet 0.38 m, 20 mm face
#     (ackerforge gear spur: DXF, STEP, STL and their checks, vs
#     bd_warehouse SpurGear build + STEP export): volume
# An install that fails or takes over 10 minutes is reported and its tool
# left out; the others are still timed.
set -uo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
runs=3
law="phi - 0.08*sin(2*phi)"
python3 -m venv "$work/venv"
pip="$work/venv/bin/pip"
have_ncgears=0
have_bdw=0
if timeout 600 "$pip" install --quiet "ncgears==0.3.1" > "$work/pip-ncgears.log" 2>&1; then
    have_ncgears=1
else
    echo "ncgears 0.3.1: install failed or took over 10 minutes; not timed (tail of the log:)"
    tail -3 "$work/pip-ncgears.log"
fi
start=$(date +%s)
if timeout 600 "$pip" install --quiet bd_warehouse > "$work/pip-bdw.log" 2>&1; then
    have_bdw=1
    echo "bd_warehouse installed in $(( $(date +%s) - start )) s ($("$work/venv/bin/python" -c 'import importlib.metadata as m; print("bd_warehouse", m.version("bd_warehouse"), "build123d", m.version("build123d"))'))"
else
    echo "bd_warehouse: install failed or took over 10 minutes; not timed (tail of the log:)"
    tail -3 "$work/pip-bdw.log"
fi
cargo build --release --quiet
bin="$root/target/release/ackerforge"

cat > "$work/bdw_spur.py" <<'PY'
import json, sys, time
t0 = time.perf_counter()
from bd_warehouse.gear import SpurGear
from build123d import export_step
t1 = time.perf_counter()
gear = SpurGear(module=1.5, tooth_count=90, pressure_angle=20, thickness=20, root_fillet=0.38 * 1.5)
t2 = time.perf_counter()
export_step(gear, sys.argv[1])
t3 = time.perf_counter()
print(json.dumps({"import_s": t1 - t0, "build_s": t2 - t1, "step_s": t3 - t2, "volume_mm3": gear.volume}))
PY

# Run a command, appending its wall time in seconds to the file $1.
timed() {
    local file=$1
    shift
    local s e rc
    s=$(date +%s.%N)
    "$@"
    rc=$?
    e=$(date +%s.%N)
    echo "$e - $s" | bc >> "$file"
    return $rc
}

for i in $(seq 1 $runs); do
    rm -rf "$work/af-pair" "$work/af-spur" "$work/nc" "$work/bdw.step"
    timed "$work/t-af-pair" "$bin" closed-pair --law "$law" --teeth 24 --module 1.5 --out "$work/af-pair" --json > "$work/af-pair.json"
    if [ $have_ncgears = 1 ]; then
        mkdir -p "$work/nc"
        (cd "$work/nc" && timed "$work/t-nc" "$work/venv/bin/ncgears" "$law" --teeth 24 --module 1.5 --name two_lobe > "$work/nc.log" 2>&1)
    fi
    timed "$work/t-af-spur" "$bin" gear spur --module 1.5 --teeth 90 --pressure-angle 20 --face-width 20 --out "$work/af-spur" --json > "$work/af-spur.json"
    if [ $have_bdw = 1 ]; then
        timed "$work/t-bdw" "$work/venv/bin/python" "$work/bdw_spur.py" "$work/bdw.step" > "$work/bdw-$i.json"
    fi
done

python3 - "$work" $have_ncgears $have_bdw <<'PY'
import glob, json, os, statistics, sys
work, have_nc, have_bdw = sys.argv[1], sys.argv[2] == "1", sys.argv[3] == "1"
def times(name):
    path = os.path.join(work, "t-" + name)
    return [float(x) for x in open(path).read().split()] if os.path.exists(path) else []
def med(name):
    t = times(name)
    return statistics.median(t) if t else float("nan")
def runs(name):
    return ", ".join("%.3f" % x for x in times(name))

print("\n== closed two-lobe pair, psi = phi - 0.08 sin(2 phi), 24 teeth, m 1.5 (wall s, median of %d alternating runs)" % len(times("af-pair")))
r = json.load(open(os.path.join(work, "af-pair.json")))
print("ackerforge closed-pair: %.3f s (runs %s); centre distance %.6f mm, transmission error %.2e / %.2e deg (drive / coast), free play %.4f..%.4f deg, failures %d"
      % (med("af-pair"), runs("af-pair"), r["center_distance_mm"], *r["transmission_error_deg"], *r["free_play_deg"], len(r["failures"])))
if have_nc:
    print("ncgears 0.3.1: %.3f s (runs %s)" % (med("nc"), runs("nc")))
    def find(d, key):
        if isinstance(d, dict):
            for k, v in d.items():
                if key in k and not isinstance(v, (dict, list)):
                    yield k, v
                yield from find(v, key)
    for path in glob.glob(os.path.join(work, "nc", "out", "two_lobe", "metadata.json")):
        m = json.load(open(path))
        for k, v in find(m, "transmission_error"):
            note = " (= %.3g deg if radians)" % (v * 57.29577951308232) if isinstance(v, float) else ""
            print("  ncgears %s = %s%s" % (k, v, note))
        for k, v in find(m, "center_distance"):
            print("  ncgears %s = %s" % (k, v))
    print("ratio ncgears / ackerforge: %.1f" % (med("nc") / med("af-pair")))

print("\n== spur gear z 90, m 1.5, alpha 20 deg, root fillet 0.57 mm, face 20 mm (wall s, median of %d alternating runs)" % len(times("af-spur")))
s = json.load(open(os.path.join(work, "af-spur.json")))
sheet = s["sheet"]
involute = next(c["value"] for c in sheet["checks"] if c["id"] == "involute-spur")
print("ackerforge gear spur (DXF, STEP, STL, data sheet, %d checks): %.3f s (runs %s); volume %.1f mm^3 (exact contours' area x face), tip / root diameter %.4f / %.4f mm, re-read DXF flanks off the involute by %.2e mm, transmission error with its mate %.2e deg, failures %d"
      % (s["checks_passed"] + len(s["failures"]), med("af-spur"), runs("af-spur"), sheet["volume_mm3"], sheet["tip_diameter_mm"], sheet["root_diameter_mm"],
         involute, max(sheet["mate"]["transmission_error_deg"]), len(s["failures"])))
if have_bdw:
    b = [json.load(open(p)) for p in sorted(glob.glob(os.path.join(work, "bdw-*.json")))]
    part = lambda k: statistics.median(x[k] for x in b)
    print("bd_warehouse SpurGear + STEP (whole process): %.3f s (runs %s); inside: import %.3f s, build %.3f s, STEP export %.3f s; volume %.1f mm^3 (OCCT)"
          % (med("bdw"), runs("bdw"), part("import_s"), part("build_s"), part("step_s"), b[-1]["volume_mm3"]))
    print("ratio bd_warehouse / ackerforge: %.1f whole process, %.1f build + STEP only" % (med("bdw") / med("af-spur"), (part("build_s") + part("step_s")) / med("af-spur")))
    print("volume bd_warehouse - ackerforge: %+.1f mm^3 (%+.3f %%)" % (b[-1]["volume_mm3"] - sheet["volume_mm3"], 100 * (b[-1]["volume_mm3"] - sheet["volume_mm3"]) / sheet["volume_mm3"]))
print("\ngoal, one spur gear with DXF, STEP, STL and its verification in <= 0.05 s: %s (%.3f s)" % ("met" if med("af-spur") <= 0.05 else "not met", med("af-spur")))
PY
