"""OpenSim 4.6's forward simulation of MoBL-ARMS with its Millard2012EquilibriumMuscles (elastic
tendons, PECM1 rigid), for sinew's elastic-tendon muscle law
(crates/sinew-engine/tests/millard_forward_opensim.rs).

    python3 tools/reference/opensim_forward_millard.py \
        ../shared/models/mobl_arms/MOBL_ARMS_fixed_41.osim tests/data/reference [VARIANT]   # 30 s

VARIANT (default `elastic`) bisects the difference between sinew and OpenSim (docs/millard.md,
"The elbow drift: bisection"):
- elastic: the model's tendons (PECM1 rigid, the others elastic), the activation pattern.
- rigid: every muscle's `ignore_tendon_compliance` set (rigid tendon), the same pattern.
- passive: the model's tendons, every activation 0 (passive fibres and tendons only).
- skeleton: every muscle off (`appliesForce` false): gravity and the limit forces alone.
- arm: the model's tendons and the pattern with every free coordinate moving but shoulder_rot
  (locked at its start: with it free OpenSim's integration fails at 0.012 s, see below).

Writes into OUT_DIR:
- millard_forward_activations.csv (`..._passive.csv` for the passive variant): the activation pattern, as knots of a piecewise-linear
  function of time per muscle (steps as 10 ms ramps, ramps, holds; deterministic, below).
- millard_forward_opensim.csv (`millard_forward_opensim_VARIANT.csv` for another variant): every
  10 ms over 1 s, the 7 free coordinates (rad); the elbow's speed (rad/s), acceleration
  (rad/s^2), muscle torque sum_i r_i F_i (N m; r_i from `computeMomentArm`) and limit-force
  torque (N m, the elbow's two CoordinateLimitForces); per muscle the tendon force (N) and fibre
  length (m).

What OpenSim simulates:
- Activations are fed, not integrated: every muscle's `ignore_activation_dynamics` is set, so its
  activation is its control, which a PrescribedController gives as the pattern. sinew sets the
  same activations every tick (its activation dynamics bypassed), so that the comparison is of
  the muscles and the skeleton alone.
- Start: the model's default pose with elbow_flexion at 60 degrees (the arm variant: and
  flexion at 10 degrees, out of EDCM's non-physiological wrap branch; START_POSE_DEG_ARM), at
  rest, fibres at equilibrium at the pattern's activations at t = 0 (`Model::equilibrateMuscles`).
- Every musculotendon length is checked between samples: a change over 2 cm in 10 ms is a wrap
  branch switch, and the run is refused.
- Gravity on; the 14 CoordinateLimitForces (springs and dampers) on, which sinew models as
  OpenSim does (crates/sinew-engine/tests/limit_forces_opensim.rs); the 4 glenohumeral
  Ligaments off (sinew's engine does not apply ligaments). No other force.
- Only the elbow moves (but in the arm variant): every other free coordinate is locked at its
  start value. With the whole arm free OpenSim itself fails at t = 0.012 s: shoulder_rot, whose
  muscles are nearly relaxed at the pattern's start, spins up (7 degrees in 12 ms), DELT1's
  tendon goes slack and its damped fibre-velocity Newton solve does not converge; the Manager
  cannot advance past 0.0122 s (also from other start poses, with 1 ms output steps, and with
  every activation raised by 0.2 it crawled, under 0.1 s in 9 minutes). With shoulder_rot alone
  locked (the arm variant) it integrates the second.
- Integrated by OpenSim's Manager (its default integrator, Runge-Kutta-Merson) at accuracy 1e-8.
"""
import csv
import datetime
import math
import os
import sys
import time

import opensim as osim

FREE = ["elv_angle", "shoulder_elv", "shoulder_rot", "elbow_flexion", "pro_sup", "deviation", "flexion"]
START_POSE_DEG = {"elbow_flexion": 60.0}
# The arm variant starts with the wrist flexed 10 degrees: at the default wrist (flexion and
# deviation 0) EDCM's path over its WrapTorus is on one of OpenSim's non-physiological
# branches (0.5306 m against 0.4445 m on the continuous one; the branch covers flexion -10 to 0
# and deviation -5 to 8 degrees at this elbow, and a second one 0.888 m long lies beside it), so
# EDCM starts at 2.6 F0 of passive force at activation 0.03; 5.6 ms later OpenSim's path jumps
# to the 0.888 m branch (3571 N, 38 F0, for 0.8 ms) and then to the continuous one, slack: the
# wrist is thrown by a wrap artefact that sinew refuses (SimulationOptions::max_length_jump).
# From flexion 10 degrees no muscle's length jumps in OpenSim's second (checked at 1 ms: no
# change over 5 mm in a millisecond), and the run below checks the 10 ms samples likewise.
START_POSE_DEG_ARM = {"elbow_flexion": 60.0, "flexion": 10.0}
# A musculotendon length changing by more than this (m) between two 10 ms samples (2 m/s) is
# one of OpenSim's wrap branches switching, not motion: the run is refused.
MAX_LENGTH_STEP = 0.02
# The whole arm fails in OpenSim itself: at t = 0.012 s DELT1's damped fibre-velocity Newton
# solve does not converge ("Fiber velocity Newton method did not converge", the Manager unable to
# advance past 0.0122 s) as the shoulder drops under gravity. First step: every free coordinate
# but the elbow locked at its start value.
MOVING = ["elbow_flexion"]
# The arm variant: every free coordinate but shoulder_rot.
MOVING_ARM = [c for c in FREE if c != "shoulder_rot"]
DURATION = 1.0
SAMPLE = 0.01
ACCURACY = 1e-8
VARIANTS = ["elastic", "rigid", "passive", "skeleton", "arm"]


def pattern(index):
    """Knots (t, a) of muscle `index`'s activation: a low hold, a 10 ms step up to a
    muscle-dependent level, a hold, a 300 ms ramp down, a 10 ms step up, a hold."""
    high = 0.15 + 0.35 * ((7 * index) % 5) / 4.0
    low = 0.03 + 0.02 * (index % 3)
    late = 0.1 + 0.2 * ((3 * index) % 4) / 3.0
    return [(0.0, low), (0.2, low), (0.21, high), (0.5, high), (0.8, 0.5 * low + 0.05), (0.85, 0.5 * low + 0.05), (0.86, late), (1.0, late)]


def main(model_path, out_dir, variant="elastic"):
    if variant not in VARIANTS:
        raise SystemExit(f"variant {variant!r} is not one of {VARIANTS}")
    osim.Logger.setLevelString("error")
    model = osim.Model(model_path)
    muscles = [osim.Millard2012EquilibriumMuscle.safeDownCast(model.getMuscles().get(i)) for i in range(model.getMuscles().getSize())]
    forces = model.getForceSet()
    for i in range(forces.getSize()):
        if forces.get(i).getConcreteClassName() == "Ligament":
            forces.get(i).set_appliesForce(False)
    for muscle in muscles:
        if variant == "rigid":
            muscle.set_ignore_tendon_compliance(True)
        if variant == "skeleton":
            muscle.set_appliesForce(False)
    elbow_limits = [osim.CoordinateLimitForce.safeDownCast(forces.get(name)) for name in ["elbow_flexion_ligaments", "elbow_flexion_damping"]]
    controller = osim.PrescribedController()
    knots = []
    for index, muscle in enumerate(muscles):
        muscle.set_ignore_activation_dynamics(True)
        controller.addActuator(muscle)
        function = osim.PiecewiseLinearFunction()
        for t, a in pattern(index):
            a = 0.0 if variant == "passive" else a
            function.addPoint(t, a)
            knots.append([muscle.getName(), f"{t:.6f}", f"{a:.6f}"])
        controller.prescribeControlForActuator(muscle.getName(), function)
    model.addController(controller)
    state = model.initSystem()
    coordinates = model.getCoordinateSet()
    for name, degrees in (START_POSE_DEG_ARM if variant == "arm" else START_POSE_DEG).items():
        coordinates.get(name).setValue(state, math.radians(degrees))
    moving = MOVING_ARM if variant == "arm" else MOVING
    for name in FREE:
        if name not in moving:
            coordinates.get(name).setLocked(state, True)
    model.equilibrateMuscles(state)

    manager = osim.Manager(model)
    manager.setIntegratorAccuracy(ACCURACY)
    state.setTime(0.0)
    manager.initialize(state)
    rows = []
    started = time.time()

    elbow = coordinates.get("elbow_flexion")

    def record(s):
        model.realizeAcceleration(s)
        row = [f"{s.getTime():.6f}"] + [f"{coordinates.get(c).getValue(s):.12g}" for c in FREE]
        muscle_torque = 0.0 if variant == "skeleton" else sum(m.computeMomentArm(s, elbow) * m.getTendonForce(s) for m in muscles)
        limit_torque = sum(f.calcLimitForce(s) for f in elbow_limits)
        row += [f"{x:.12g}" for x in [elbow.getSpeedValue(s), elbow.getAccelerationValue(s), muscle_torque, limit_torque]]
        for m in muscles:
            row += [f"{m.getTendonForce(s):.12g}", f"{m.getFiberLength(s):.12g}"]
        rows.append(row)

    lengths = []

    def check_paths(s):
        now = [m.getLength(s) for m in muscles]
        if lengths:
            for m, a, b in zip(muscles, lengths[-1], now):
                if abs(b - a) > MAX_LENGTH_STEP:
                    raise SystemExit(f"{m.getName()}'s length jumps from {a:.4f} to {b:.4f} m at {s.getTime():.3f} s: a wrap branch switch (see START_POSE_DEG_ARM)")
        lengths.append(now)

    record(state)
    check_paths(state)
    steps = int(round(DURATION / SAMPLE))
    for k in range(1, steps + 1):
        state = manager.integrate(k * SAMPLE)
        record(state)
        check_paths(state)
    elapsed = time.time() - started

    os.makedirs(out_dir, exist_ok=True)
    provenance = [
        f"# OpenSim {osim.GetVersionAndDate()}, {os.path.basename(model_path)} ({os.path.getsize(model_path)} bytes)",
        f"# tools/reference/opensim_forward_millard.py, {datetime.date.today().isoformat()}; Manager accuracy {ACCURACY}, {elapsed:.0f} s of wall clock",
        "# activations fed (ignore_activation_dynamics), gravity and CoordinateLimitForces on, Ligaments off; start: defaults, " + ", ".join(f"{c} {d:g} deg" for c, d in (START_POSE_DEG_ARM if variant == "arm" else START_POSE_DEG).items()) + ", equilibrateMuscles",
        f"# variant {variant}: " + {"elastic": "the model's tendons, the activation pattern", "rigid": "every tendon rigid (ignore_tendon_compliance), the activation pattern", "passive": "the model's tendons, every activation 0", "skeleton": "every muscle off", "arm": "the model's tendons, the activation pattern"}[variant],
        f"# moving: {' '.join(moving)}; every other free coordinate locked at its start (the whole arm fails in OpenSim at 0.012 s: DELT1's fibre-velocity Newton solve)",
    ]
    suffix = "" if variant == "elastic" else f"_{variant}"
    # The variants but `passive` share the pattern (the skeleton's muscles take it but apply nothing).
    # The arm variant leaves the committed pattern (written by the elastic run) as it is.
    pattern_suffix = "_passive" if variant == "passive" else ""
    if variant != "arm":
        with open(os.path.join(out_dir, f"millard_forward_activations{pattern_suffix}.csv"), "w", newline="") as f:
            f.write("\n".join(provenance) + "\n")
            writer = csv.writer(f)
            writer.writerow(["muscle", "time_s", "activation"])
            writer.writerows(knots)
    with open(os.path.join(out_dir, f"millard_forward_opensim{suffix}.csv"), "w", newline="") as f:
        f.write("\n".join(provenance) + "\n")
        writer = csv.writer(f)
        header = ["time_s"] + [f"{c}_rad" for c in FREE]
        header += ["elbow_flexion_speed_rad_s", "elbow_flexion_acceleration_rad_s2", "elbow_flexion_muscle_torque_Nm", "elbow_flexion_limit_torque_Nm"]
        for m in muscles:
            header += [f"{m.getName()}_tendon_force_N", f"{m.getName()}_fiber_length_m"]
        writer.writerow(header)
        writer.writerows(rows)
    print(f"{len(rows)} rows in {elapsed:.1f} s")


if __name__ == "__main__":
    main(*sys.argv[1:4])
