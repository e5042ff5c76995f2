"""MuJoCo 4.0.0's own muscle functions on a grid: writes the two tables that
crates/sinew-muscle/tests/mujoco_reference.rs compares sinew's muscle model with.

    python3 -m venv .venv-mujoco && .venv-mujoco/bin/pip install mujoco==4.0.0
    .venv-mujoco/bin/python tools/reference/mujoco_muscle_tables.py crates/sinew-muscle/tests/data

- mujoco_muscle_functions.csv: mju_muscleGain and mju_muscleBias for four parameter sets
  (range0, range1, force, scale, lmin, lmax, vmax, fpmax, fvmax) with acc0 = 1, at 13 actuator
  lengths from lengthrange0 - 0.05 to lengthrange1 + 0.05 m and 9 velocities from -2 to 2 m/s.
- mujoco_muscle_dynamics.csv: mju_muscleDynamics(ctrl, act, (tau_act, tau_deact,
  smoothing_width)) for three time-constant sets, ctrl and act in np.linspace(0, 1, 6).

Inputs are printed with 9 significant digits ('%.9g'), outputs with Python's repr (round trip).
No model file is read: the functions are MuJoCo's code alone.
"""
import csv
import os
import sys

import mujoco
import numpy as np

PARAMETER_SETS = [
    # (range0, range1, force, scale, lmin, lmax, vmax, fpmax, fvmax), (lengthrange0, lengthrange1)
    ((0.75, 1.05, 100.0, 200.0, 0.5, 1.6, 1.5, 1.3, 1.2), (0.2, 0.3)),
    ((0.6, 1.2, 525.1, 200.0, 0.5, 1.6, 1.5, 1.3, 1.2), (0.25, 0.4)),
    ((0.8, 1.1, 1177.4, 200.0, 0.6, 1.4, 1.0, 1.5, 1.4), (0.1, 0.16)),
    ((0.7, 1.0, 250.0, 200.0, 0.3, 1.8, 2.0, 1.1, 1.6), (0.3, 0.34)),
]
ACC0 = 1.0
VELOCITIES = [-2, -1.5, -1, -0.5, 0, 0.5, 1, 1.5, 2]
DYNAMICS_SETS = [(0.01, 0.04, 0.0), (0.01, 0.04, 0.5), (0.02, 0.06, 0.0)]
LEVELS = np.linspace(0.0, 1.0, 6)  # 0.6 is 0.6000000000000001 here, as in the committed table


def g(x):
    return "%.9g" % x


def main(out_dir):
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, "mujoco_muscle_functions.csv"), "w", newline="") as f:
        w = csv.writer(f)  # csv.writer ends rows with \r\n, as the committed tables have
        w.writerow(["set", "range0", "range1", "force", "scale", "lmin", "lmax", "vmax", "fpmax", "fvmax",
                    "lengthrange0", "lengthrange1", "acc0", "actuator_length", "actuator_velocity", "gain", "bias"])
        for index, (prm, lengthrange) in enumerate(PARAMETER_SETS):
            prm_array = np.array(prm, dtype=np.float64)
            lr = np.array(lengthrange, dtype=np.float64)
            for length in np.linspace(lengthrange[0] - 0.05, lengthrange[1] + 0.05, 13):
                for velocity in VELOCITIES:
                    gain = mujoco.mju_muscleGain(float(length), float(velocity), lr, ACC0, prm_array)
                    bias = mujoco.mju_muscleBias(float(length), lr, ACC0, prm_array)
                    w.writerow([index, *[repr(p) for p in prm], repr(lengthrange[0]), repr(lengthrange[1]), repr(ACC0),
                                g(length), g(velocity), repr(float(gain)), repr(float(bias))])
    with open(os.path.join(out_dir, "mujoco_muscle_dynamics.csv"), "w", newline="") as f:
        w = csv.writer(f)  # csv.writer ends rows with \r\n, as the committed tables have
        w.writerow(["tau_act", "tau_deact", "smoothing_width", "ctrl", "act", "act_dot"])
        for prm in DYNAMICS_SETS:
            prm_array = np.array(prm, dtype=np.float64)
            for ctrl in LEVELS:
                for act in LEVELS:
                    act_dot = mujoco.mju_muscleDynamics(float(ctrl), float(act), prm_array)
                    w.writerow([repr(prm[0]), repr(prm[1]), repr(prm[2]), g(ctrl), g(act), repr(float(act_dot))])


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "crates/sinew-muscle/tests/data")
