#!/usr/bin/env bash
# The demo: the paper's experiment (section VI) in the host simulator, every method, five
# periods, with the step-by-step pictures. BUILD is a host build directory.
set -euo pipefail
build=${1:-build/host-release}
out="$build/demo"
mkdir -p "$out/svg"
echo "== eta_sim: the paper's scenario, ETA in its four modes and CGO, 5 periods"
"$build/bin/eta_sim" --scenario paper --method all --steps 5 --svg "$out/svg" --json "$out/paper.json"
echo "== the run viewer: $out/svg/index.html (every method side by side, slider, tables, charts; one SVG per step and method beside it), results: $out/paper.json"
