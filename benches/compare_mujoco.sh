#!/usr/bin/env bash
# sinew bench beside MuJoCo 4.0 on the same machine in one run: both excite every muscle with
# 0.5 + 0.5 sin(2π t + phase) and step at 1 ms on one thread; prints both JSON lines and the ratio.
#   python3 -m venv .venv-mujoco && .venv-mujoco/bin/pip install mujoco==4.0.0
#   benches/compare_mujoco.sh [.venv-mujoco/bin/python] [seconds]
# sinew under its default integrator (RK4), on 2 path threads, under `--integrator verlet-kick`
# (two dynamics evaluations a tick) and `--integrator implicit-fast` (one).
set -euo pipefail
cd "$(dirname "$0")/.."
python="${1:-.venv-mujoco/bin/python}"
seconds="${2:-5}"
cargo build --release -q -p sinew-cli
sinew_bin="${CARGO_TARGET_DIR:-target}/release/sinew"
mujoco=$("$python" ../shared/tools/mujoco_baseline.py ../shared/models/mujoco/uitb_mobl_arms/bm_model_mujoco4.xml --seconds "$seconds")
sinew=$("$sinew_bin" bench --model mobl_arms --seconds "$seconds" 2>/dev/null)
sinew2=$("$sinew_bin" bench --model mobl_arms --seconds "$seconds" --threads 2 2>/dev/null)
fast=$("$sinew_bin" bench --model mobl_arms --seconds "$seconds" --integrator implicit-fast 2>/dev/null)
verlet=$("$sinew_bin" bench --model mobl_arms --seconds "$seconds" --integrator verlet-kick 2>/dev/null)
echo "$mujoco"
echo "$sinew"
echo "$sinew2"
echo "$fast"
echo "$verlet"
python3 - "$mujoco" "$sinew" "$sinew2" "$fast" "$verlet" <<'PY'
import json, sys
m, s, s2, f, v = (json.loads(a) for a in sys.argv[1:])
print(f"sinew/MuJoCo steps per second: {s['steps_per_second'] / m['steps_per_second']:.3f} (RK4, the default, 1 thread), "
      f"{s2['steps_per_second'] / m['steps_per_second']:.3f} (2 path threads), "
      f"{f['steps_per_second'] / m['steps_per_second']:.3f} (implicit fast, 1 thread), "
      f"{v['steps_per_second'] / m['steps_per_second']:.3f} (Verlet and the kick, 1 thread); "
      f"muscles {s['muscles']} vs {m['muscles']}")
PY
