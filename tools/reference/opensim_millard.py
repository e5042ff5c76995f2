"""OpenSim 4.6's Millard2012EquilibriumMuscle on MoBL-ARMS's 50 muscles: its curves, and the
muscle's state at equilibrium with a compliant and with a rigid tendon, for sinew-muscle's
`millard` module (crates/sinew-muscle/tests/millard_opensim.rs).

    .venv-opensim/bin/python tools/reference/opensim_millard.py \
        ../shared/models/mobl_arms/MOBL_ARMS_fixed_41.osim tests/data/reference     # ~1 min

Writes into OUT_DIR:
- millard_curves.csv: every muscle's five curves as its finalised muscle holds them (the
  ActiveForceLengthCurve, FiberForceLengthCurve, ForceVelocityCurve, TendonForceLengthCurve,
  and the ForceVelocityInverseCurve the muscle builds privately, reconstructed here with the
  end slopes Millard2012EquilibriumMuscle gives it: half the near-vmax slopes): value and first
  derivative on 25 points spanning each curve's domain and a margin outside it.
- millard_equilibria.csv: every muscle at 4 poses x 3 activations (0, 0.25, 1), tendon compliant
  (the model as it is: PECM1 has ignore_tendon_compliance) and rigid (every muscle's
  ignore_tendon_compliance set): after Model::equilibrateMuscles at zero speed ("static"), and
  with the coordinates moving and every elastic-tendon fibre 2% longer than at equilibrium
  ("moving": the damped fibre-velocity solve of an elastic tendon out of equilibrium, the path
  speed times cos(pennation) of a rigid one).

The coordinates are set directly (coupled coordinates at their defaults: only the musculotendon
lengths and speeds matter here, and they are written out as the inputs).
"""
import argparse
import csv
import math
import os

import opensim as osim

POSES = {
    "default": {},
    "elbow120_pronated45": {"elbow_flexion": 120.0, "pro_sup": 45.0},
    "shoulder_elv90_elbow20": {"shoulder_elv": 90.0, "elbow_flexion": 20.0, "shoulder_rot": 30.0},
    "wrist_flexion60_deviation20": {"flexion": 60.0, "deviation": 20.0, "elbow_flexion": 60.0},
}
SPEEDS_DEG = {"elv_angle": 40.0, "shoulder_elv": -60.0, "shoulder_rot": 50.0, "elbow_flexion": 120.0, "pro_sup": -90.0, "deviation": 30.0, "flexion": -100.0}
ACTIVATIONS = [0.0, 0.25, 1.0]
STRETCH = 1.02  # the "moving" case's fibre lengths, relative to equilibrium (elastic tendons)
POINTS = 25


def muscles(model):
    return [osim.Millard2012EquilibriumMuscle.safeDownCast(model.getMuscles().get(i)) for i in range(model.getMuscles().getSize())]


def grid(lo, hi):
    return [lo + (hi - lo) * i / (POINTS - 1) for i in range(POINTS)]


def curve_rows(model):
    rows = []
    for m in muscles(model):
        fal = m.getActiveForceLengthCurve()
        fpe = m.getFiberForceLengthCurve()
        fv = m.getForceVelocityCurve()
        fse = m.getTendonForceLengthCurve()
        inverse = osim.ForceVelocityInverseCurve(
            0.5 * fv.getConcentricSlopeNearVmax(), fv.getConcentricSlopeNearVmax(), fv.getIsometricSlope(),
            0.5 * fv.getEccentricSlopeNearVmax(), fv.getEccentricSlopeNearVmax(), fv.getMaxEccentricVelocityForceMultiplier(),
            fv.getConcentricCurviness(), fv.getEccentricCurviness())
        e_iso = fse.getStrainAtOneNormForce()
        domains = {
            "active_force_length": (fal, fal.getMinActiveFiberLength() - 0.1, fal.getMaxActiveFiberLength() + 0.1),
            "fiber_force_length": (fpe, 0.9 + fpe.getStrainAtZeroForce(), 1.2 + fpe.getStrainAtOneNormForce()),
            "force_velocity": (fv, -1.2, 1.2),
            "force_velocity_inverse": (inverse, -0.1, fv.getMaxEccentricVelocityForceMultiplier() + 0.1),
            "tendon_force_length": (fse, 0.99, 1.0 + 2.0 * e_iso),
        }
        for name, (curve, lo, hi) in domains.items():
            for x in grid(lo, hi):
                rows.append([m.getName(), name, f"{x:.12g}", f"{curve.calcValue(x):.12g}", f"{curve.calcDerivative(x, 1):.12g}"])
    return rows


def set_pose(model, state, pose, speeds):
    coords = model.getCoordinateSet()
    for i in range(coords.getSize()):
        c = coords.get(i)
        c.setValue(state, math.radians(pose[c.getName()]) if c.getName() in pose else c.getDefaultValue(), False)
        c.setSpeedValue(state, math.radians(SPEEDS_DEG.get(c.getName(), 0.0)) if speeds else 0.0)


def equilibrium_rows(osim_path, tendon):
    model = osim.Model(osim_path)
    if tendon == "rigid":
        for m in muscles(model):
            m.set_ignore_tendon_compliance(True)
    state = model.initSystem()
    rows = []
    for pose_name, pose in POSES.items():
        for activation in ACTIVATIONS:
            set_pose(model, state, pose, speeds=False)
            model.realizePosition(state)
            for m in muscles(model):
                m.setActivation(state, activation)
            model.equilibrateMuscles(state)
            for case in ("static", "moving"):
                if case == "moving":
                    set_pose(model, state, pose, speeds=True)
                    model.realizePosition(state)
                    for m in muscles(model):
                        m.setFiberLength(state, STRETCH * m.getFiberLength(state))
                model.realizeDynamics(state)
                for m in muscles(model):
                    rows.append([
                        tendon, pose_name, case, m.getName(), f"{activation:.6f}",
                        *(f"{v:.12g}" for v in (
                            m.getLength(state), m.getLengtheningSpeed(state), m.getFiberLength(state), m.getPennationAngle(state),
                            m.getTendonLength(state), m.getActiveForceLengthMultiplier(state), m.getPassiveForceMultiplier(state),
                            m.getForceVelocityMultiplier(state), m.getFiberVelocity(state), m.getActiveFiberForce(state),
                            m.getPassiveFiberElasticForce(state), m.getPassiveFiberDampingForce(state), m.getPassiveFiberForce(state),
                            m.getFiberForceAlongTendon(state), m.getTendonForce(state))),
                    ])
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("osim")
    parser.add_argument("out_dir")
    args = parser.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)
    model = osim.Model(args.osim)
    model.initSystem()
    with open(os.path.join(args.out_dir, "millard_curves.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["muscle", "curve", "x", "value", "derivative"])
        w.writerows(curve_rows(model))
    with open(os.path.join(args.out_dir, "millard_equilibria.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["tendon_model", "pose", "case", "muscle", "activation", "mtu_length_m", "mtu_speed_mps", "fiber_length_m",
                    "pennation_angle_rad", "tendon_length_m", "active_force_length_mult", "passive_force_mult", "force_velocity_mult",
                    "fiber_velocity_mps", "active_fiber_force_N", "passive_elastic_fiber_force_N", "passive_damping_fiber_force_N",
                    "passive_fiber_force_N", "fiber_force_along_tendon_N", "tendon_force_N"])
        for tendon in ("compliant", "rigid"):
            w.writerows(equilibrium_rows(args.osim, tendon))
    print("OpenSim", osim.GetVersionAndDate())


if __name__ == "__main__":
    main()
