#!/usr/bin/env bash
# sinew bench beside MuJoCo 4.0 on the same machine in one run: both excite every muscle with
# 0.5 + 0.5 sin(2π t + phase) and step at 1 ms on one thread; prints every JSON line and the ratios.
#   python3 -m venv .venv-mujoco && .venv-mujoco/bin/pip install mujoco==4.0.0
#   benches/compare_mujoco.sh [.venv-mujoco/bin/python] [seconds]
# sinew under its default integrator (the generalized-α method: one evaluation a step), on 2 path
# threads, and under `--integrator rk4` (the default before issue 17), `implicit-fast` and
# `verlet-kick`.
set -euo pipefail
cd "$(dirname "$0")/.."
python="${1:-.venv-mujoco/bin/python}"
seconds="${2:-5}"
cargo build --release -q -p sinew-cli
sinew_bin="${CARGO_TARGET_DIR:-target}/release/sinew"
mujoco=$("$python" ../shared/tools/mujoco_baseline.py ../shared/models/mujoco/uitb_mobl_arms/bm_model_mujoco4.xml --seconds "$seconds")
sinew=$("$sinew_bin" bench --model mobl_arms --seconds "$seconds" 2>/dev/null)
sinew2=$("$sinew_bin" bench --model mobl_arms --seconds "$seconds" --threads 2 2>/dev/null)
rk4=$("$sinew_bin" bench --model mobl_arms --seconds "$seconds" --integrator rk4 2>/dev/null)
fast=$("$sinew_bin" bench --model mobl_arms --seconds "$seconds" --integrator implicit-fast 2>/dev/null)
verlet=$("$sinew_bin" bench --model mobl_arms --seconds "$seconds" --integrator verlet-kick 2>/dev/null)
for line in "$mujoco" "$sinew" "$sinew2" "$rk4" "$fast" "$verlet"; do echo "$line"; done
python3 - "$mujoco" "$sinew" "$sinew2" "$rk4" "$fast" "$verlet" <<'PY'
import json, sys
m, s, s2, r, f, v = (json.loads(a) for a in sys.argv[1:])
ratio = lambda x: x["steps_per_second"] / m["steps_per_second"]
print(f"sinew/MuJoCo steps per second: {ratio(s):.3f} (generalized-α, the default, 1 thread), "
      f"{ratio(s2):.3f} (2 path threads), {ratio(r):.3f} (RK4), {ratio(f):.3f} (implicit fast), "
      f"{ratio(v):.3f} (Verlet and the kick); muscles {s['muscles']} vs {m['muscles']}")
PY
