#!/usr/bin/env bash
# sinew and MuJoCo 4.0 on the same MJCF file in one run (issue 19): `sinew bench --model <xml>`
# (sinew_engine::mjcf, MuJoCo's mj_step reproduced) beside ../shared/tools/mujoco_baseline.py,
# both at 1 ms with the script's excitations, one thread, in interleaved pairs; prints each
# pair's JSON lines and ratio.
#   python3 -m venv .venv-mujoco && .venv-mujoco/bin/pip install mujoco==4.0.0
#   benches/compare_mujoco_mjcf.sh [model.xml] [python] [seconds] [pairs]
set -euo pipefail
cd "$(dirname "$0")/.."
model="${1:-../shared/models/mujoco/myoarm_r/myoarm_r.xml}"
python="${2:-.venv-mujoco/bin/python}"
seconds="${3:-5}"
pairs="${4:-3}"
cargo build --release -q -p sinew-cli
sinew_bin="${CARGO_TARGET_DIR:-target}/release/sinew"
for _ in $(seq "$pairs"); do
    sinew=$("$sinew_bin" bench --model "$model" --seconds "$seconds" 2>/dev/null)
    mujoco=$("$python" ../shared/tools/mujoco_baseline.py "$model" --seconds "$seconds")
    echo "$sinew"
    echo "$mujoco"
    python3 - "$sinew" "$mujoco" <<'PY'
import json, sys
s, m = (json.loads(a) for a in sys.argv[1:])
print(f"sinew/MuJoCo steps per second: {s['steps_per_second'] / m['steps_per_second']:.3f} ({s['steps_per_second']:.0f} / {m['steps_per_second']:.0f})")
PY
done
