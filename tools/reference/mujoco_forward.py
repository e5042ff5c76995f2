"""MuJoCo 4.0's forward simulation of an MJCF model for 1 s under known excitations: the reference
of sinew-engine's `tests/mujoco_forward.rs` (issue 19: sinew within 1 degree RMS of MuJoCo's joint
angles, same excitations, same start, MuJoCo's own integrator settings).

The model runs exactly as its file sets it up (`<option>`: time step, integrator, solver; nothing
is changed). The start: every joint no `<equality><joint>` sets at the value given below (others
0), each coupled joint set exactly to its polynomial (as `mujoco_myoarm.py` does), at rest,
activations 0. Before every `mj_step` the excitations are set to

    ctrl_i(t) = mean_i + amplitude_i * sin(2 pi frequency_i t + phase_i)

at the step's start time `t = d.time` (MuJoCo clamps them to `ctrlrange`), with `mean` uniform in
[0, MEAN], `amplitude` uniform in [0, AMPLITUDE], `frequency` uniform in [0.5, 3] Hz and `phase`
uniform in [0, 2 pi) from numpy's default_rng(seed), muscle by muscle.

The start and the excitations are chosen so that no contact becomes active in the second (sinew
does not simulate MuJoCo's contacts; the script checks `d.ncon` is 0 after every step and stops
otherwise). `arm26_limits` is arm26 under excitations (seed 19) that drive its elbow into its
lower limit at 0.26 s (the soft limit lets it 3 degrees past and pushes it back over the next
quarter second): MuJoCo's soft limit alone, without couplings. `uitb_mobl_arms` (the uitb MoBL-ARMS conversion, GPL: read from
../shared, never copied) starts every joint at the middle of its range and reaches limits in 71
of its 500 steps, with no contact. MyoArm's arm falls onto its thorax within 0.5-0.9 s under every excitation tried
(seeds 19-23, means 0.2-0.5, amplitudes 0.1-0.2, shoulder elevations 1.2 and 2 rad at the
start), where the file's humerus-thorax `<pair>` acts: its run disables MuJoCo's contacts
(`mjDSBL_CONTACT`, as `<flag contact="disable"/>` would), the one change to the file's settings. For arm26 and the elbow no joint limit becomes active either (checked likewise), so
those runs test the smooth dynamics alone; MyoArm's fingers and wrist reach their limits within
a quarter of a second at any excitation, so its run has limits active (the script prints in how
many steps) and tests sinew's MuJoCo limits too. Equality constraints (MyoArm's 11 couplings) act
throughout: MuJoCo's are soft (solref 0.02, solimp 0.9999), sinew's exact; `myoarm_stiff_couplings`
is MyoArm's run with MuJoCo's equalities five times stiffer (`eq_solref` 0.004 s), the one change.

Usage (from the repository's root; the full model folders in ../shared, MuJoCo needs their meshes):
    pip install mujoco==4.0.0
    python3 tools/reference/mujoco_forward.py arm26 \
        ../shared/models/mujoco/myoconverter_arm26/arm26_cvt3_mujoco4.xml crates/sinew-engine/tests/data/mujoco_forward
    python3 tools/reference/mujoco_forward.py arm26_limits \
        ../shared/models/mujoco/myoconverter_arm26/arm26_cvt3_mujoco4.xml crates/sinew-engine/tests/data/mujoco_forward
    python3 tools/reference/mujoco_forward.py uitb_mobl_arms \
        ../shared/models/mujoco/uitb_mobl_arms/bm_model_mujoco4.xml crates/sinew-engine/tests/data/mujoco_forward
    python3 tools/reference/mujoco_forward.py myoelbow \
        ../shared/models/mujoco/myoelbow_1dof6muscles/myoelbow_1dof6muscles.xml crates/sinew-engine/tests/data/mujoco_forward
    python3 tools/reference/mujoco_forward.py myoarm \
        ../shared/models/mujoco/myoarm_r/myoarm_r.xml crates/sinew-engine/tests/data/mujoco_forward
    python3 tools/reference/mujoco_forward.py myoarm_stiff_couplings \
        ../shared/models/mujoco/myoarm_r/myoarm_r.xml crates/sinew-engine/tests/data/mujoco_forward

Output: `<name>_controls.csv` (muscle, mean, amplitude, frequency in Hz, phase in rad, in
actuator order) and `<name>_trajectory.csv` (time in s, then every joint's qpos in rad, MuJoCo's
joint order, every SAMPLE seconds from 0 to 1 s), numbers to 9 decimals (rounding 5e-10 rad).
"""
import csv
import math
import os
import sys

import mujoco
import numpy as np

DURATION = 1.0
SAMPLE = 0.01
DECIMALS = 9

# Per model: the start of the free joints (rad; joints not named start at 0, or with "*" at the
# middle of their range, rounded to 1 mrad), the seed, the excitations' largest mean
# and amplitude, whether joint limits may become active, and whether MuJoCo's contacts stay on.
CONFIGS = {
    "arm26": {"start": {"r_shoulder_elev": 0.3, "r_elbow_flex": 1.2}, "seed": 20, "mean": 0.3, "amplitude": 0.3, "limits": False, "contacts": True},
    "arm26_limits": {"start": {"r_shoulder_elev": 0.3, "r_elbow_flex": 1.2}, "seed": 19, "mean": 0.3, "amplitude": 0.3, "limits": True, "contacts": True},
    "uitb_mobl_arms": {"start": {"*": "middle"}, "seed": 19, "mean": 0.2, "amplitude": 0.2, "limits": True, "contacts": True},
    "myoelbow": {"start": {"r_elbow_flex": 1.2}, "seed": 22, "mean": 0.3, "amplitude": 0.3, "limits": False, "contacts": True},
    "myoarm": {"start": {"*": "middle", "shoulder_elv_r": 2.0}, "seed": 19, "mean": 0.1, "amplitude": 0.1, "limits": True, "contacts": False},
    # The same with MuJoCo's equality constraints five times stiffer (solref 0.004 s, the least
    # `refsafe` allows at 2 ms): the diagnosis of MyoArm's remaining difference from sinew.
    "myoarm_stiff_couplings": {"start": {"*": "middle", "shoulder_elv_r": 2.0}, "seed": 19, "mean": 0.1, "amplitude": 0.1, "limits": True, "contacts": False, "eq_solref": [0.004, 1.0]},
}


def poly_value(coefficients, x):
    value = 0.0
    for c in reversed(coefficients):
        value = value * x + c
    return value


def start_state(m, d, start):
    d.time = 0.0
    d.qpos[:] = m.qpos0
    for j in range(m.njnt):
        name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j)
        if name in start:
            d.qpos[m.jnt_qposadr[j]] = start[name]
        elif "*" in start:
            d.qpos[m.jnt_qposadr[j]] = round(float(m.jnt_range[j].mean()), 3)
    for e in range(m.neq):
        if m.eq_type[e] != mujoco.mjtEq.mjEQ_JOINT or not m.eq_active0[e]:
            continue
        j1, j2 = m.eq_obj1id[e], m.eq_obj2id[e]
        a1, a2 = m.jnt_qposadr[j1], m.jnt_qposadr[j2]
        d.qpos[a1] = m.qpos0[a1] + poly_value(m.eq_data[e][:5], d.qpos[a2] - m.qpos0[a2])
    d.qvel[:] = 0
    d.act[:] = 0
    mujoco.mj_forward(m, d)


def main(name, model_path, out_dir):
    config = CONFIGS[name]
    m = mujoco.MjModel.from_xml_path(model_path)
    d = mujoco.MjData(m)
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_EULER, "sinew reproduces MuJoCo's Euler"
    if not config["contacts"]:
        m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    if "eq_solref" in config:
        m.eq_solref[:] = config["eq_solref"]
    rng = np.random.default_rng(config["seed"])
    controls = []
    for i in range(m.nu):
        mean, amplitude = rng.uniform(0, config["mean"]), rng.uniform(0, config["amplitude"])
        frequency, phase = rng.uniform(0.5, 3.0), rng.uniform(0, 2 * math.pi)
        controls.append((mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_ACTUATOR, i), mean, amplitude, frequency, phase))
    start_state(m, d, config["start"])
    equality_rows = sum(1 for e in range(m.neq) if m.eq_type[e] == mujoco.mjtEq.mjEQ_JOINT and m.eq_active0[e])
    steps = round(DURATION / m.opt.timestep)
    every = round(SAMPLE / m.opt.timestep)
    rows = [[0.0] + list(d.qpos)]
    limited_steps = 0
    for step in range(1, steps + 1):
        t = d.time
        for i, (_, mean, amplitude, frequency, phase) in enumerate(controls):
            d.ctrl[i] = mean + amplitude * math.sin(2 * math.pi * frequency * t + phase)
        mujoco.mj_step(m, d)
        limits = [r for r in range(d.nefc) if d.efc_type[r] == mujoco.mjtConstraint.mjCNSTR_LIMIT_JOINT]
        limited_steps += bool(limits)
        if d.ncon != 0 or d.nefc != equality_rows + len(limits) or (limits and not config["limits"]):
            active = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, d.efc_id[r]) for r in limits]
            sys.exit(f"{name}: at t = {d.time:.3f} s a contact or a limit is active (ncon {d.ncon}, limits {active}); choose another start or smaller excitations")
        if step % every == 0:
            rows.append([step * m.opt.timestep] + list(d.qpos))
    os.makedirs(out_dir, exist_ok=True)
    joints = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(m.njnt)]
    with open(os.path.join(out_dir, f"{name}_controls.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["muscle", "mean", "amplitude", "frequency", "phase"])
        for muscle, *numbers in controls:
            w.writerow([muscle] + [f"{x:.{DECIMALS}f}" for x in numbers])
    with open(os.path.join(out_dir, f"{name}_trajectory.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["time"] + joints)
        for row in rows:
            w.writerow([f"{x:.{DECIMALS}f}" for x in row])
    moved = np.max(np.abs(np.array(rows)[:, 1:] - np.array(rows[0][1:])), axis=0)
    print(f"{name}: {steps} steps of {m.opt.timestep} s, largest excursion {np.degrees(moved.max()):.1f} deg ({joints[int(np.argmax(moved))]}), a limit active in {limited_steps} steps")


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
