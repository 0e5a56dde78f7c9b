#!/usr/bin/env bash
# What the communication step does to the answers (docs/assessment.md, "How the step moves
# the answers"): the three built-in conditions, in-process at the fixed step, at 0.2, 0.1
# (the default), 0.05, 0.025 and 0.0125 ms, and under the variable-step master with h_min
# 0.0125 ms. Prints per condition and run the verdict, the drag torque, both pad forces and
# the advance margin.
#
#   scripts/step_convergence.sh            # about 20 s on 2 cores
#   SEALDRAG=path/to/sealdrag scripts/step_convergence.sh
set -euo pipefail
source "$(dirname "$0")/assess_runs.sh"
steps=(2e-4 1e-4 5e-5 2.5e-5 1.25e-5)
for h in "${steps[@]}"; do
  run "$h" --no-map --fields none --step "$h"
done
run adaptive --no-map --fields none --adaptive --step 1.25e-5
python3 - "$out" "${steps[@]}" <<'EOF'
import json
import sys

out, steps = sys.argv[1], sys.argv[2:]
names = steps + ["adaptive"]
runs = {h: json.load(open(f"{out}/{h}.json"))["conditions"] for h in names}
label = {h: f"{float(h) * 1e3:g} ms" for h in steps} | {"adaptive": "var. 0.0125"}
print(f"{'condition':12} {'step':>11} {'drag':>5} {'torque [N m]':>12} {'inner pad [N]':>13}"
      f" {'outer pad [N]':>13} {'advance margin [um]':>19}")
for k, name in enumerate(r["name"] for r in runs[steps[0]]):
    for h in names:
        r = runs[h][k]
        print(f"{name:12} {label[h]:>11} {str(r['drag']):>5} {r['drag_torque_nm']:12.4f}"
              f" {r['inner_pad_force_n']:13.3f} {r['outer_pad_force_n']:13.3f}"
              f" {r['margins']['advance_um']:19.3f}")
EOF
