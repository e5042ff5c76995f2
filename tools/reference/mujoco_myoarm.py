"""MuJoCo 4.0's tendon lengths, tendon moments and joint-space mass matrix of an MJCF model at 200
seeded random poses: the reference of sinew-mjcf's tests (`crates/sinew-mjcf/tests/mujoco_reference.rs`)
for MyoArm, MyoSuite's elbow and MyoConverter's arm26.

Poses: every joint that no `<equality><joint>` sets is drawn uniformly in its range
(numpy's default_rng(19)); each coupled joint (`joint1` of an equality) is then set exactly to its
polynomial of `joint2`, `q1 - q1_0 = sum_k c_k (q2 - q2_0)^k` (MuJoCo's `mjEQ_JOINT` with `qpos0`),
i.e. the state in which MuJoCo's equality constraints hold with zero violation, as MuJoCo's
solver drives them to be. At that qpos, `mj_forward` gives `ten_length`, the sparse `ten_J`
(d ten_length / d qpos, the tendon moments) and `qM`, made dense by `mj_fullM`.

Usage (from the repository's root):
    pip install mujoco==4.0.0
    python3 tools/reference/mujoco_myoarm.py ../shared/models/mujoco/myoarm_r/myoarm_r.xml \
        crates/sinew-mjcf/tests/data/mujoco_myoarm.json
    python3 tools/reference/mujoco_myoarm.py \
        ../shared/models/mujoco/myoconverter_arm26/arm26_cvt3_mujoco4.xml \
        crates/sinew-mjcf/tests/data/mujoco_arm26.json
    python3 tools/reference/mujoco_myoarm.py \
        ../shared/models/mujoco/myoelbow_1dof6muscles/myoelbow_1dof6muscles.xml \
        crates/sinew-mjcf/tests/data/mujoco_myoelbow.json

MuJoCo needs every mesh the file names, so the inputs are the full model folders in ../shared
(MyoArm and the elbow from myo-sim 0.2.3; arm26 from MyoConverter); `crates/sinew-mjcf/tests/data/`
`myoarm_r/`, `myoelbow/` and `arm26/` hold byte-identical copies of their XML.

Output (JSON): `joints`, `tendons` (MuJoCo order), `moment_pattern` ([tendon, dof], every entry
of ten_J above 1e-12 at some pose, row by row; all others are below 1e-12 at every pose),
`mass_pattern` ([row, column], row >= column, likewise for the lower triangle of the mass matrix) and per pose `qpos`,
`ten_length` (m), `ten_moment` (m per rad, in `moment_pattern` order) and `mass_matrix`
(kg m^2, in `mass_pattern` order). Numbers are printed with 12 decimals (absolute rounding
5e-13 m or kg m^2, far below the tests' 1e-9).
"""
import json
import os
import sys

import mujoco
import numpy as np

POSES = 200
SEED = 19
DECIMALS = 12
# Entries never above this at any pose are rounding noise of structural zeros (MuJoCo's ten_J
# holds values of 1e-17 where a tendon's motion cancels); they are left out and stated as zero.
NEGLIGIBLE = 1e-12


def poly_value(coefficients, x):
    value = 0.0
    for c in reversed(coefficients):
        value = value * x + c
    return value


def main(model_path, out_path):
    m = mujoco.MjModel.from_xml_path(model_path)
    d = mujoco.MjData(m)
    assert all(int(t) in (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE)) for t in m.jnt_type)
    couplings = []
    for e in range(m.neq):
        assert int(m.eq_type[e]) == int(mujoco.mjtEq.mjEQ_JOINT)
        j1, j2 = m.eq_obj1id[e], m.eq_obj2id[e]
        assert j2 >= 0, "an equality without joint2 is not sampled here"
        couplings.append((m.jnt_qposadr[j1], m.jnt_qposadr[j2], list(m.eq_data[e][:5])))
    coupled = {c[0] for c in couplings}
    rng = np.random.default_rng(SEED)
    poses, masses, moments = [], [], []
    for _ in range(POSES):
        q = m.qpos0.copy()
        for j in range(m.njnt):
            a = m.jnt_qposadr[j]
            if a not in coupled:
                lo, hi = m.jnt_range[j] if m.jnt_limited[j] else (-np.pi, np.pi)
                q[a] = rng.uniform(lo, hi)
        for a1, a2, c in couplings:
            q[a1] = m.qpos0[a1] + poly_value(c, q[a2] - m.qpos0[a2])
        d.qpos[:] = q
        mujoco.mj_forward(m, d)
        full = np.zeros((m.nv, m.nv))
        mujoco.mj_fullM(m, d, full)
        moment = np.zeros((m.ntendon, m.nv))
        mujoco.mju_sparse2dense(moment, d.ten_J, m.ten_J_rownnz, m.ten_J_rowadr, m.ten_J_colind)
        masses.append(full)
        moments.append(moment)
        poses.append({"qpos": q.tolist(), "ten_length": d.ten_length.tolist()})
    moving = np.any(np.abs(np.array(moments)) > NEGLIGIBLE, axis=0)
    structure = [[t, j] for t in range(m.ntendon) for j in range(m.nv) if moving[t, j]]
    nonzero = np.any(np.abs(np.array(masses)) > NEGLIGIBLE, axis=0)
    pattern = [[i, j] for i in range(m.nv) for j in range(i + 1) if nonzero[i, j]]
    for pose, full, moment in zip(poses, masses, moments):
        pose["ten_moment"] = [moment[t, j] for t, j in structure]
        pose["mass_matrix"] = [full[i, j] for i, j in pattern]

    def fixed(values):
        return "[" + ", ".join(("0" if v == 0 else f"{v:.{DECIMALS}f}".rstrip("0").rstrip(".")) for v in values) + "]"

    names = lambda kind, n: [mujoco.mj_id2name(m, kind, i) for i in range(n)]
    with open(out_path, "w") as f:
        f.write("{\n")
        f.write(f'  "mujoco_version": "{mujoco.__version__}",\n  "model": "{os.path.basename(model_path)}",\n  "seed": {SEED},\n')
        f.write(f'  "joints": {json.dumps(names(mujoco.mjtObj.mjOBJ_JOINT, m.njnt))},\n')
        f.write(f'  "tendons": {json.dumps(names(mujoco.mjtObj.mjOBJ_TENDON, m.ntendon))},\n')
        f.write(f'  "moment_pattern": {json.dumps(structure)},\n')
        f.write(f'  "mass_pattern": {json.dumps(pattern)},\n')
        f.write('  "poses": [\n')
        for k, pose in enumerate(poses):
            body = ", ".join(f'"{key}": {fixed(pose[key])}' for key in ("qpos", "ten_length", "ten_moment", "mass_matrix"))
            f.write("    {" + body + "}" + (",\n" if k + 1 < len(poses) else "\n"))
        f.write("  ]\n}\n")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
