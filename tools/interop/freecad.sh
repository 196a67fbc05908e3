#!/usr/bin/env bash
# FreeCAD as a manual interop check (Debian's freecad, about 1.4 GB, so
# not in the CI stage): build a template and read every STEP, STL and DXF
# it writes with freecadcmd, printing validity, volume, area and read time
# per file. Usage: tools/interop/freecad.sh [TEMPLATE] (default: the
# thesis template). Exits 1 when a file fails.
set -euo pipefail
cd "$(dirname "$0")/../.."
# Debian names the console binary freecadcmd, upstream FreeCADCmd.
cmd=$(command -v freecadcmd || command -v FreeCADCmd) || { echo "freecadcmd not found: apt-get install freecad" >&2; exit 2; }
template=${1:-templates/terrain-vehicle.toml}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cargo build --release --quiet
./target/release/ackerforge build "$template" --out "$work/out" > /dev/null
ACKERFORGE_OUT="$work/out" "$cmd" tools/interop/freecad_report.py 2>&1 | grep -v '^FreeCAD \|^(C) \|^FreeCAD is free' | tee "$work/report.txt"
grep -q '^freecad: 0 failed' "$work/report.txt"
