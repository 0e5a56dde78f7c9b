#!/usr/bin/env bash
# How well the numerics determine a free pad's end gap (docs/cosim.md, "Where it is weaker").
# Runs the default verdict map (seal squeeze x vehicle mass, 12 points x 3 conditions,
# in-process) at the reference numerics (fixed 0.1 ms step, the film's multi-rate stepping
# at its caps: 5 ms, 50 ms at rest) and at three other settings: the step halved, the film
# solved at every step, and the variable-step master. For each it prints the largest
# difference of a free pad's gap (a pad without force in the reference) from the reference,
# how many differ by more than 0.1 um, and the largest difference of a drag torque beyond 1 %
# or 0.01 N m (the variable-step master's agreement test, tests/cosim_adaptive.rs) as a
# multiple of that.
#
#   scripts/free_pad_gaps.sh            # about 2 minutes on 2 cores
#   SEALDRAG=path/to/sealdrag scripts/free_pad_gaps.sh
set -euo pipefail
source "$(dirname "$0")/assess_runs.sh"
map=(--map seal_squeeze=0.1,0.15,0.2,0.25 --map vehicle_mass_kg=2000,2750,3500)
echo "running the default verdict map four times:" >&2
run reference "${map[@]}"
run half-step "${map[@]}" --step 5e-5
run film-every-step "${map[@]}" --set film_lag_max_s=0
run variable-step "${map[@]}" --adaptive
python3 - "$out" <<'EOF'
import json
import sys

out = sys.argv[1]


def cells(name):
    with open(f"{out}/{name}.json") as f:
        return [c for p in json.load(f)["map"] for c in p["conditions"]]


ref = cells("reference")
print(f"{'variant':16} {'free pads':>9} {'largest gap diff [um]':>22} {'> 0.1 um':>9}"
      f" {'torque diff / tolerance':>24}")
for name in ("half-step", "film-every-step", "variable-step"):
    diffs, torque = [], 0.0  # torque: the largest |difference| / max(1 %, 0.01 N m)
    for r, c in zip(ref, cells(name)):
        for gap, force in (("inner_gap_um", "inner_pad_force_n"),
                           ("outer_gap_um", "outer_pad_force_n")):
            if r[force] <= 0.0:
                diffs.append(abs(c[gap] - r[gap]))
        tol = max(0.01 * abs(r["drag_torque_nm"]), 0.01)
        torque = max(torque, abs(c["drag_torque_nm"] - r["drag_torque_nm"]) / tol)
    over = sum(d > 0.1 for d in diffs)
    print(f"{name:16} {len(diffs):9d} {max(diffs):22.3f} {over:9d} {torque:24.2f}")
EOF
