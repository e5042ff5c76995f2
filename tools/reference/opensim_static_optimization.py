"""OpenSim 4.6's StaticOptimization for three motions: on MoBL-ARMS, the validation scenario's
keyframes without its barbell (assets/scenarios/validation.ron) and Arm26's reach renamed onto
MoBL-ARMS (crates/sinew-input/tests/data/arm26_reach.mot's two curves on shoulder_elv and
elbow_flexion); on OpenSim's Arm26 itself, that reach. Writes
tests/data/reference/static_optimization.json, read by
crates/sinew-engine/tests/static_optimization_opensim.rs.

    python3 -m venv .venv-opensim && .venv-opensim/bin/pip install opensim==4.6 numpy
    .venv-opensim/bin/python tools/reference/opensim_static_optimization.py \
        ../shared/models/mobl_arms/MOBL_ARMS_fixed_41.osim ../shared/models/arm26/opensim/arm26.osim \
        tests/data/reference/static_optimization.json

What it does, per motion (MoBL-ARMS's names; Arm26 has 2 free coordinates, no couplers, no
ligaments, no limit forces, and Thelen2003 muscles):

1. The target q(t) of the free coordinates, sampled here from the motion's own formula (not by
   running sinew): validation.ron's keyframes eased by 3s^2 - 2s^3 between successive keyframes
   (sinew-lab's `TargetMotion::Scripted`; coordinates a keyframe leaves out keep their value),
   or Arm26's reach, shoulder_elv (r_shoulder_elev) = 22.5 (1 - cos(2 pi t / 3)) deg and
   elbow_flexion (r_elbow_flex) = 10 + 50 (1 - cos(pi t)) deg
   (tools/reference/opensim_arm26_reach.py), MoBL-ARMS's other five at the model's defaults.
   q and its exact derivative q' at 100 Hz, the 13 coupled coordinates following their
   CoordinateCouplerConstraints (q_dep = s f(q_ind), u_dep = s f'(q_ind) u_ind), make the
   states storage (all 20 values and speeds).
2. StaticOptimization as OpenSim's AnalyzeTool runs it (begin at the first frame, step at the
   others): activation exponent 2, use_muscle_physiology true (each muscle's force per unit
   activation is `calcInextensibleTendonActiveFiberForce(s, 1)`: rigid tendon, active
   force-length, force-velocity), convergence criterion 1e-8 (1e-10 made IPOPT's restoration
   fail at two frames), the muscles' own control bounds [0.01, 1]. Its desired accelerations
   are the derivatives of its own GCV splines (degree 5) of the speed columns, which this
   script evaluates the same way (`GCVSplineSet(5, states)`) and records as `qddot`.
3. Reserve actuators: a CoordinateActuator on each free (unconstrained) coordinate, optimal
   force RHO = 0.1 N m, controls unbounded, so the criterion is sum a^2 + sum (r / 0.1 N m)^2:
   a 1 N m reserve costs as much as 100 muscles at full activation.
4. The four Ligaments are switched off (sinew applies none); the 14 CoordinateLimitForces act.
5. At each recorded frame, OpenSim's generalized forces: with every actuator's force
   overridden, udot of the free coordinates is affine in the reserve torques; solving for the
   torques that give `qddot` with all muscles at zero force is OpenSim's inverse dynamics in
   the free coordinates (`tau`: gravity, velocity terms, coupler-constraint forces and limit
   forces included; what the muscles and reserves must make). Also `limit_torque` (each
   CoordinateLimitForce's calcLimitForce on its own coordinate, summed) and, per muscle, what
   OpenSim's SO used and ignored: `active_force` (calcInextensibleTendonActiveFiberForce at
   a = 1, N), `passive_force` (the fibre force-length curve at the rigid-tendon fibre length,
   along the tendon, N; Thelen's by its formula; OpenSim's SO overrides each muscle's force
   with a * active_force and so leaves it out), `fiber_length` (rigid-tendon fibre length over
   the optimal one, constant pennation height: l_f = sqrt((l - l_slack)^2 + (l_opt sin
   alpha_opt)^2)) and `fiber_velocity` (over optimal length times max contraction velocity).
   The script checks how `active_force` compares with F0 fal(l_f) fv(v_f) for the Millard
   muscles: it has no pennation cosine (it is the fibre's force, not the tendon's:
   opensim-core issue 4390), and stays within 1.5% of it (a remainder this script does not
   explain).
"""
import argparse
import json
import math

import numpy as np
import opensim as osim

RHO = 0.1
RATE = 100.0
CONVERGENCE = 1e-8

# validation.ron's keyframes (degrees), in order; a keyframe's missing coordinates keep their value.
VALIDATION_KEYFRAMES = [
    (0.0, {"elv_angle": 90.0, "shoulder_elv": 10.0, "shoulder_rot": 0.0, "elbow_flexion": 10.0, "pro_sup": 0.0, "deviation": 0.0, "flexion": 0.0}),
    (1.5, {"elbow_flexion": 115.0}),
    (3.0, {"elbow_flexion": 10.0}),
    (4.5, {"elv_angle": 90.0, "shoulder_elv": 85.0}),
    (6.0, {"shoulder_elv": 10.0}),
    (7.0, {"elv_angle": 10.0}),
    (8.3, {"shoulder_elv": 85.0}),
    (9.7, {"shoulder_elv": 10.0}),
    (10.7, {"elv_angle": -60.0}),
    (12.0, {"shoulder_elv": 45.0}),
    (13.4, {"shoulder_elv": 30.0, "elbow_flexion": 90.0}),
    (14.9, {"elbow_flexion": 10.0}),
    (16.4, {"elbow_flexion": 90.0}),
]


def validation_motion(free, defaults):
    """q, q', q'' (rad) at time t of the eased keyframes (sinew-lab's TargetMotion::Scripted)."""
    times = [k[0] for k in VALIDATION_KEYFRAMES]
    poses, current = [], dict(defaults)
    for _, degrees in VALIDATION_KEYFRAMES:
        for name, value in degrees.items():
            current[name] = math.radians(value)
        poses.append(np.array([current[n] for n in free]))

    def at(t):
        k = max(i for i, tk in enumerate(times) if tk <= t) if t >= times[0] else 0
        if k + 1 >= len(times):
            return poses[-1], np.zeros(7), np.zeros(7)
        span = times[k + 1] - times[k]
        s = (t - times[k]) / span
        d = poses[k + 1] - poses[k]
        return poses[k] + d * s * s * (3 - 2 * s), d * 6 * s * (1 - s) / span, d * (6 - 12 * s) / span ** 2

    keys = times[1:-1]
    # 40 frames 0.4 s apart, each at least 0.1 s from a keyframe (where q'' jumps and the spline
    # rounds the corner).
    frames = []
    for k in range(41):
        t = 0.2 + 0.4 * k
        if min(abs(t - tk) for tk in keys) < 0.1:
            t += 0.15
        if t < 16.3:
            frames.append(round(t, 6))
    return at, times[-1], frames


def reach_motion(free, defaults, shoulder, elbow):
    """Arm26's reach (tools/reference/opensim_arm26_reach.py) on coordinates `shoulder` and
    `elbow`, the other free coordinates at their defaults."""
    base = np.array([defaults[n] for n in free])
    s, e = free.index(shoulder), free.index(elbow)

    def at(t):
        q, u, a = base.copy(), np.zeros(len(free)), np.zeros(len(free))
        w1, w2 = 2 * math.pi / 3.0, 2 * math.pi / 2.0
        q[s] = math.radians(22.5 * (1 - math.cos(w1 * t)))
        u[s] = math.radians(22.5 * w1 * math.sin(w1 * t))
        a[s] = math.radians(22.5 * w1 * w1 * math.cos(w1 * t))
        q[e] = math.radians(10 + 50 * (1 - math.cos(w2 * t)))
        u[e] = math.radians(50 * w2 * math.sin(w2 * t))
        a[e] = math.radians(50 * w2 * w2 * math.cos(w2 * t))
        return q, u, a

    return at, 6.0, [round(0.1 + 0.2 * k, 6) for k in range(29)]


class Arm:
    """A model without its ligaments, with a reserve on each free (unconstrained) coordinate."""

    def __init__(self, path):
        self.model = osim.Model(path)
        state = self.model.initSystem()
        coords = self.model.getCoordinateSet()
        self.free = [coords.get(i).getName() for i in range(coords.getSize()) if not coords.get(i).isConstrained(state)]
        forces = self.model.getForceSet()
        self.ligaments = []
        for i in range(forces.getSize()):
            if forces.get(i).getConcreteClassName() == "Ligament":
                forces.get(i).set_appliesForce(False)
                self.ligaments.append(forces.get(i).getName())
        for name in self.free:
            reserve = osim.CoordinateActuator(name)
            reserve.setName("reserve_" + name)
            reserve.setOptimalForce(RHO)
            reserve.setMinControl(-math.inf)
            reserve.setMaxControl(math.inf)
            self.model.addForce(reserve)
        self.state = self.model.initSystem()
        self.coords = self.model.getCoordinateSet()
        self.names = [self.coords.get(i).getName() for i in range(self.coords.getSize())]
        self.couplers = []
        cs = self.model.getConstraintSet()
        for i in range(cs.getSize()):
            c = osim.CoordinateCouplerConstraint.safeDownCast(cs.get(i))
            if c is not None:
                scale = float(c.getPropertyByName("scale_factor").toString())
                self.couplers.append((c.getDependentCoordinateName(), c.getIndependentCoordinateNames().get(0), scale, c.getFunction()))
        self.defaults = {n: self.coords.get(n).getDefaultValue() for n in self.free}
        self.muscles = [self.model.getMuscles().get(i) for i in range(self.model.getMuscles().getSize())]
        acts = self.model.getActuators()
        self.actuators = [osim.ScalarActuator.safeDownCast(acts.get(i)) for i in range(acts.getSize())]
        self.reserves = [a for a in self.actuators if a.getName().startswith("reserve_")]
        # The largest |F0 fal fv - active_force| / (F0 fal fv) seen over Millard muscles (the
        # fibre kinematics check; None for a model without them).
        self.worst_active_check = None
        self.limits = [osim.CoordinateLimitForce.safeDownCast(forces.get(i)) for i in range(forces.getSize()) if forces.get(i).getConcreteClassName() == "CoordinateLimitForce"]

    def all_coordinates(self, q_free, u_free):
        """All 20 values and speeds, the coupled ones from their constraint functions."""
        q = dict(zip(self.free, q_free))
        u = dict(zip(self.free, u_free))
        for dep, indep, scale, f in self.couplers:
            x = osim.Vector(1, q[indep])
            q[dep] = scale * f.calcValue(x)
            u[dep] = scale * f.calcDerivative(osim.StdVectorInt([0]), x) * u[indep]
        return [q[n] for n in self.names], [u[n] for n in self.names]

    def set_state(self, t, q_free, u_free):
        q, u = self.all_coordinates(q_free, u_free)
        self.state.setTime(t)
        for n, qi, ui in zip(self.names, q, u):
            c = self.coords.get(n)
            c.setValue(self.state, qi, False)
            c.setSpeedValue(self.state, ui)
        self.model.realizeVelocity(self.state)

    def states_storage(self, motion, duration):
        labels = osim.ArrayStr()
        labels.append("time")
        for n in self.names:
            path = self.coords.get(n).getAbsolutePathString()
            labels.append(path + "/value")
            labels.append(path + "/speed")
        storage = osim.Storage()
        storage.setColumnLabels(labels)
        for i in range(int(round(duration * RATE)) + 1):
            t = i / RATE
            q_free, u_free, _ = motion(t)
            q, u = self.all_coordinates(q_free, u_free)
            row = osim.ArrayDouble()
            for qi, ui in zip(q, u):
                row.append(qi)
                row.append(ui)
            storage.append(t, row)
        return storage

    def free_accelerations(self, forces):
        """udot of the free coordinates with every actuator's force overridden to `forces`."""
        for act, f in zip(self.actuators, forces):
            act.overrideActuation(self.state, True)
            act.setOverrideActuation(self.state, f)
        self.model.realizeAcceleration(self.state)
        return np.array([self.coords.get(n).getAccelerationValue(self.state) for n in self.free])

    def generalized_forces(self, qddot):
        """OpenSim's inverse dynamics in the free coordinates: the reserve torques that give
        `qddot` with all muscles at zero force."""
        na = len(self.actuators)
        zero = np.zeros(na)
        base = self.free_accelerations(zero)
        columns = []
        for j in range(len(self.free)):
            forces = zero.copy()
            forces[na - len(self.free) + j] = 1.0
            columns.append(self.free_accelerations(forces) - base)
        A = np.array(columns).T
        tau = np.linalg.solve(A, qddot - base)
        for act in self.actuators:
            act.overrideActuation(self.state, False)
        return tau

    def muscle_quantities(self):
        """Per muscle: OpenSim SO's force per unit activation, the passive force it leaves out,
        and the rigid-tendon normalised fibre length and velocity."""
        out = {"active_force": [], "passive_force": [], "fiber_length": [], "fiber_velocity": []}
        for act in self.actuators:
            act.overrideActuation(self.state, False)
        self.model.realizeVelocity(self.state)
        for mus in self.muscles:
            l_opt, alpha0, l_s = mus.getOptimalFiberLength(), mus.getPennationAngleAtOptimalFiberLength(), mus.getTendonSlackLength()
            length, speed = mus.getLength(self.state), mus.getLengtheningSpeed(self.state)
            height = l_opt * math.sin(alpha0)
            along = max(length - l_s, 1e-9)
            fiber = math.hypot(along, height)
            cos_alpha = along / fiber
            velocity = speed * cos_alpha
            active = mus.calcInextensibleTendonActiveFiberForce(self.state, 1.0)
            millard = osim.Millard2012EquilibriumMuscle.safeDownCast(mus)
            thelen = osim.Thelen2003Muscle.safeDownCast(mus)
            if millard is not None:
                check = mus.getMaxIsometricForce() * millard.getActiveForceLengthCurve().calcValue(fiber / l_opt) * millard.getForceVelocityCurve().calcValue(velocity / (l_opt * mus.getMaxContractionVelocity()))
                self.worst_active_check = max(self.worst_active_check or 0.0, abs(check - active) / max(check, 1.0))
                passive = millard.getFiberForceLengthCurve().calcValue(fiber / l_opt)
            else:
                # Thelen (2003): (exp(k_PE (l - 1) / e0) - 1) / (exp(k_PE) - 1) above the optimum.
                k, e0 = thelen.get_KshapePassive(), thelen.get_FmaxMuscleStrain()
                passive = (math.exp(k * (fiber / l_opt - 1) / e0) - 1) / (math.exp(k) - 1) if fiber > l_opt else 0.0
            out["active_force"].append(active)
            out["passive_force"].append(mus.getMaxIsometricForce() * passive * cos_alpha)
            out["fiber_length"].append(fiber / l_opt)
            out["fiber_velocity"].append(velocity / (l_opt * mus.getMaxContractionVelocity()))
        return out


def limit_torques(arm):
    """The coordinate-limit forces' generalized forces on the free coordinates (N m) at the
    arm's state: each acts on its own coordinate, all of which are free."""
    arm.model.realizeVelocity(arm.state)
    tau = np.zeros(len(arm.free))
    for lim in arm.limits:
        name = lim.getPropertyByName("coordinate").toString()
        tau[arm.free.index(name)] += lim.calcLimitForce(arm.state)
    return tau


def run(arm, model_name, name, motion, duration, frames):
    storage = arm.states_storage(motion, duration)
    splines = osim.GCVSplineSet(5, storage)
    so = osim.StaticOptimization()
    so.setModel(arm.model)
    so.setStatesStore(storage)
    so.setActivationExponent(2.0)
    so.setUseMusclePhysiology(True)
    so.setConvergenceCriterion(CONVERGENCE)
    so.setMaxIterations(2000)
    so.setUseModelForceSet(True)
    so.setStepInterval(1)
    records = []
    for k, t in enumerate(frames):
        q, u, a_exact = motion(t)
        arm.set_state(t, q, u)
        for act in arm.actuators:
            act.overrideActuation(arm.state, False)
        if k == 0:
            so.begin(arm.state)
        else:
            so.step(arm.state, k)
        qddot = []
        for n in arm.free:
            index = storage.getStateIndex(arm.coords.get(n).getAbsolutePathString() + "/speed", 0)
            qddot.append(splines.get(index).calcDerivative(osim.StdVectorInt([0]), osim.Vector(1, t)))
        qddot = np.array(qddot)
        arm.set_state(t, q, u)
        tau = arm.generalized_forces(qddot)
        quantities = arm.muscle_quantities()
        records.append({"time": t, "q": q, "qdot": u, "qddot": qddot, "qddot_exact": a_exact, "tau": tau,
                        "limit_torque": limit_torques(arm), **quantities})
    activations, forces = so.getActivationStorage(), so.getForceStorage()
    labels = [activations.getColumnLabels().get(i) for i in range(1, activations.getColumnLabels().getSize())]
    force_labels = [forces.getColumnLabels().get(i) for i in range(1, forces.getColumnLabels().getSize())]
    rows = {}
    for r in range(activations.getSize()):
        vec = activations.getStateVector(r)
        frc = forces.getStateVector(r).getData()
        rows[round(vec.getTime(), 6)] = ([vec.getData().get(i) for i in range(vec.getSize())], [frc.get(i) for i in range(frc.getSize())])
    muscles = [m.getName() for m in arm.muscles]
    reserve_names = ["reserve_" + n for n in arm.free]
    out_frames = []
    worst_constraint, worst_force = 0.0, 0.0
    for rec in records:
        values, force = rows[round(rec["time"], 6)]
        a = [values[labels.index(m)] for m in muscles]
        f = [force[force_labels.index(m)] for m in muscles]
        reserves = [values[labels.index(r)] * RHO for r in reserve_names]
        # OpenSim's SO set each muscle's force to a * active_force (no passive force).
        worst_force = max(worst_force, max(abs(fi - ai * ci) for fi, ai, ci in zip(f, a, rec["active_force"])))
        # What the muscles made: tau minus the reserves (the SO's equality constraints).
        arm.set_state(rec["time"], rec["q"], rec["qdot"])
        made = arm.free_accelerations(np.array(f + reserves))
        worst_constraint = max(worst_constraint, float(np.max(np.abs(made - rec["qddot"]))))
        out_frames.append({
            "time": rec["time"],
            "q": rnd(rec["q"]), "qdot": rnd(rec["qdot"]), "qddot": rnd(rec["qddot"]), "qddot_exact": rnd(rec["qddot_exact"]),
            "tau": rnd(rec["tau"]), "limit_torque": rnd(rec["limit_torque"]), "reserves": rnd(reserves),
            "activations": rnd(a), "active_force": rnd(rec["active_force"]), "passive_force": rnd(rec["passive_force"]),
            "fiber_length": rnd(rec["fiber_length"]), "fiber_velocity": rnd(rec["fiber_velocity"]),
        })
        for act in arm.actuators:
            act.overrideActuation(arm.state, False)
    print(f"{name}: {len(out_frames)} frames; force = a * active_force within {worst_force:.2e} N; "
          f"active_force = F0 fal fv within {arm.worst_active_check} relative (Millard muscles); "
          f"accelerations made within {worst_constraint:.2e} rad/s^2 of the splined ones")
    return {"name": name, "model": model_name, "free_coordinates": arm.free, "duration": duration, "frames": out_frames, "muscles": muscles,
            "checks": {"force_minus_activation_times_active_force_max_N": worst_force, "active_force_over_F0_fal_fv_minus_1_max": arm.worst_active_check, "acceleration_constraint_max_rad_s2": worst_constraint},
            "ligaments_off": arm.ligaments}


def rnd(values, digits=7):
    return [float(f"{float(v):.{digits}g}") for v in values]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("mobl_arms", help="MOBL_ARMS_fixed_41.osim")
    parser.add_argument("arm26", help="OpenSim's arm26.osim")
    parser.add_argument("out")
    args = parser.parse_args()
    motions = []
    arm = Arm(args.mobl_arms)
    at, duration, frames = validation_motion(arm.free, arm.defaults)
    motions.append(run(arm, "mobl_arms", "validation_without_barbell", at, duration, frames))
    arm = Arm(args.mobl_arms)
    at, duration, frames = reach_motion(arm.free, arm.defaults, "shoulder_elv", "elbow_flexion")
    motions.append(run(arm, "mobl_arms", "arm26_reach_on_mobl_arms", at, duration, frames))
    arm = Arm(args.arm26)
    at, duration, frames = reach_motion(arm.free, arm.defaults, "r_shoulder_elev", "r_elbow_flex")
    motions.append(run(arm, "arm26", "arm26_reach", at, duration, frames))
    doc = {
        "note": "OpenSim 4.6 StaticOptimization on MoBL-ARMS (ligaments off, reserves on the 7 free coordinates) and Arm26 (reserves on its 2); see tests/data/reference/README.md and tools/reference/opensim_static_optimization.py",
        "opensim_version": osim.GetVersion(),
        "model_files": {"mobl_arms": "MOBL_ARMS_fixed_41.osim", "arm26": "arm26.osim"},
        "settings": {"activation_exponent": 2, "use_muscle_physiology": True, "convergence_criterion": CONVERGENCE, "muscle_control_bounds": [0.01, 1.0],
                     "reserve_optimal_force_N_m": RHO, "states_rate_hz": RATE, "spline": "GCVSplineSet degree 5 of the speeds (SO's own desired accelerations)"},
        "motions": motions,
    }
    with open(args.out, "w") as f:
        json.dump(doc, f, separators=(",", ":"))


if __name__ == "__main__":
    main()
