#!/usr/bin/env bash
# The demo, until the simulator lands: solve a few public MILPs with eta's solver and run the
# unit tests once. BUILD is a host build directory.
set -euo pipefail
build=${1:-build/host-release}
here=$(cd "$(dirname "$0")/.." && pwd)
data="$here/../shared/data"
echo "== eta's MILP solver on public instances (reference optima in shared/data/README.md)"
if [ -d "$data" ]; then
  for f in netlib/afiro netlib/sc50a miplib3/p0033 miplib3/flugpl miplib3/mod008; do
    printf '%-16s ' "$(basename "$f")"
    "$build/bin/eta_milp" "$data/$f.mps"
  done
else
  echo "(no ../shared/data beside the checkout: skipping the public instances)"
fi
echo "== unit tests"
"$build/bin/eta_tests" --test-suite=milp --duration=false | tail -n 3
