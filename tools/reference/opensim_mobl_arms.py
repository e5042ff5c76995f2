"""OpenSim 4.6's own outputs for MoBL-ARMS: regenerates the reference tables of
tests/data/reference/ (see its README.md) from ../shared/models/mobl_arms/MOBL_ARMS_fixed_41.osim.

    python3 -m venv .venv-opensim && .venv-opensim/bin/pip install opensim==4.6 numpy
    .venv-opensim/bin/python tools/reference/opensim_mobl_arms.py \
        ../shared/models/mobl_arms/MOBL_ARMS_fixed_41.osim OUT_DIR [--only summary,poses,moment_arms,matrix,dynamics]

Writes into OUT_DIR (compare with tests/data/reference/ before replacing it):
- mobl_arms_summary.json: what OpenSim reports of the model (counts, coordinates, bodies,
  joints, coupling constraints, wrap objects, muscles with curves, path points and wraps, the
  other forces, the four sweeps' definitions).
- mobl_arms_poses.json: the 28 poses (every other point of each sweep): all 20 coordinates, each
  body's origin p and rotation R in ground (x_ground = R x_body + p), every musculotendon length.
- mobl_arms_moment_arms.csv: every muscle at each pose of its sweep: length, OpenSim's
  computeMomentArm, -dL/dq by central differences (h = 1e-5 rad), fd_kink (1 where the two
  one-sided differences disagree by more than 1 mm: a path discontinuity inside +-h).
- mobl_arms_moment_arm_matrix.csv: the same moment arms against all 7 free coordinates.
- mobl_arms_dynamics.json: G = dq_all/dq_free, the mass matrix G^T M G (M = calcM permuted from
  mobility to coordinate order), gravity torques +dV/dq_free by central differences (h = 1e-6)
  and from the InverseDynamicsSolver, with and without the phantom bodies.

Everywhere the 13 coupled coordinates follow their CoordinateCouplerConstraints exactly
(q_dep = scale * f(q_indep)), set directly rather than by assembly.
"""
import argparse
import json
import math
import os

import numpy as np
import opensim as osim

FREE = ["elv_angle", "shoulder_elv", "shoulder_rot", "elbow_flexion", "pro_sup", "deviation", "flexion"]
SWEEPS = [
    {"sweep": "elbow_flexion", "coordinate": "elbow_flexion", "start_deg": 0.0, "stop_deg": 130.0, "points": 14, "other_overrides_deg": {"pro_sup": 0.0}, "others": "model defaults"},
    {"sweep": "shoulder_elv", "coordinate": "shoulder_elv", "start_deg": 0.0, "stop_deg": 90.0, "points": 14, "other_overrides_deg": {}, "others": "model defaults"},
    {"sweep": "shoulder_rot", "coordinate": "shoulder_rot", "start_deg": -45.0, "stop_deg": 45.0, "points": 14, "other_overrides_deg": {}, "others": "model defaults"},
    {"sweep": "pro_sup_at_elbow85", "coordinate": "pro_sup", "start_deg": -90.0, "stop_deg": 90.0, "points": 14, "other_overrides_deg": {"elbow_flexion": 85.0}, "others": "model defaults"},
]
PHANTOMS = ["clavphant", "scapphant", "humphant", "humphant1", "proximal_row"]


def pd(obj, name, i=0):
    """A double property of an OpenSim object, by name."""
    return osim.PropertyHelper.getValueDouble(obj.getPropertyByName(name), i)


def vec(v, n=3):
    return [float(v.get(i)) for i in range(n)]


def property_value(text):
    """An OpenSim property's text as a number or bool where it is one (else the text)."""
    if text in ("true", "false"):
        return text == "true"
    try:
        return float(text)
    except ValueError:
        return text


def function_json(f):
    kind = f.getConcreteClassName()
    if kind in ("SimmSpline", "PiecewiseLinearFunction"):
        g = getattr(osim, kind).safeDownCast(f)
        named = {"name": f.getName()} if f.getName() else {}
        return {"type": kind, **named, "x": [g.getX(i) for i in range(g.getSize())], "y": [g.getY(i) for i in range(g.getSize())]}
    if kind == "LinearFunction":
        g = osim.LinearFunction.safeDownCast(f)
        return {"type": kind, "name": f.getName(), "coefficients": [g.getSlope(), g.getIntercept()]}
    if kind == "Constant":
        return {"type": kind, "name": f.getName(), "value": osim.Constant.safeDownCast(f).getValue()}
    return {"type": kind, "name": f.getName()}


class Mobl:
    def __init__(self, path):
        self.model = osim.Model(path)
        self.state = self.model.initSystem()
        self.coords = self.model.getCoordinateSet()
        self.names = [self.coords.get(i).getName() for i in range(self.coords.getSize())]
        self.couplers = []
        cs = self.model.getConstraintSet()
        for i in range(cs.getSize()):
            c = osim.CoordinateCouplerConstraint.safeDownCast(cs.get(i))
            if c is not None:
                self.couplers.append((c.getDependentCoordinateName(), c.getIndependentCoordinateNames().get(0), pd(c, "scale_factor"), c.getFunction()))
        self.defaults = {n: self.coords.get(n).getDefaultValue() for n in FREE}
        self.muscles = self.model.getMuscles()

    def set_free(self, free):
        """Sets the free coordinates (dict name -> rad) and the coupled ones from their functions."""
        q = {}
        for n in FREE:
            q[n] = free[n]
        for dep, indep, scale, f in self.couplers:
            x = osim.Vector(1, q[indep])
            q[dep] = scale * f.calcValue(x)
        for n in self.names:
            self.coords.get(n).setValue(self.state, q[n], False)
        self.model.realizePosition(self.state)
        return q

    def lengths(self, free):
        self.set_free(free)
        return [self.muscles.get(i).getLength(self.state) for i in range(self.muscles.getSize())]

    def sweep_free(self, sweep, angle_deg):
        free = dict(self.defaults)
        for n, v in sweep["other_overrides_deg"].items():
            free[n] = math.radians(v)
        free[sweep["coordinate"]] = math.radians(angle_deg)
        return free

    def poses(self):
        for sweep in SWEEPS:
            angles = np.linspace(sweep["start_deg"], sweep["stop_deg"], sweep["points"])
            for index in range(0, sweep["points"], 2):
                yield sweep, index, float(angles[index])


def summary(m, model_file):
    model, state = m.model, m.state
    coords = []
    constraint_of = {dep: None for dep, _, _, _ in m.couplers}
    cs = model.getConstraintSet()
    for i in range(cs.getSize()):
        c = osim.CoordinateCouplerConstraint.safeDownCast(cs.get(i))
        if c is not None:
            constraint_of[c.getDependentCoordinateName()] = c.getName()
    for n in m.names:
        c = m.coords.get(n)
        kind = {1: "rotational", 2: "translational", 3: "coupled"}.get(int(c.getMotionType()), str(c.getMotionType()))
        rng = [c.getRangeMin(), c.getRangeMax()]
        dependent = constraint_of.get(n) is not None
        coords.append({"name": n, "joint": c.getJoint().getName(), "motion_type": kind, "range": rng,
                       "range_deg": [math.degrees(r) for r in rng], "default": c.getValue(state), "default_deg": math.degrees(c.getValue(state)),
                       "clamped": c.getDefaultClamped(), "locked": c.getDefaultLocked(), "dependent": dependent,
                       "driven_by_constraint": constraint_of.get(n)})
    bodies, joints = [], []
    parent_of = {}
    js = model.getJointSet()
    for i in range(js.getSize()):
        j = js.get(i)
        parent = j.getParentFrame().findBaseFrame().getName()
        child = j.getChildFrame().findBaseFrame().getName()
        parent_of[child] = (parent, j.getName())
        entry = {"name": j.getName(), "type": j.getConcreteClassName(), "parent_body": parent, "child_body": child}
        for key, frame in (("parent_offset", j.getParentFrame()), ("child_offset", j.getChildFrame())):
            offset = osim.PhysicalOffsetFrame.safeDownCast(frame)
            entry[key] = {"translation": vec(offset.get_translation()), "orientation_body_fixed_xyz": vec(offset.get_orientation())}
        entry["coordinates"] = [j.get_coordinates(k).getName() for k in range(j.numCoordinates())]
        custom = osim.CustomJoint.safeDownCast(j)
        if custom is not None:
            st = custom.getSpatialTransform()
            axes = []
            for k in range(6):
                a = st.getTransformAxis(k)
                names = a.getCoordinateNamesInArray()
                axes.append({"axis_name": a.getName(), "axis": vec(a.getAxis()), "coordinates": [names.get(c) for c in range(names.getSize())],
                             "function": function_json(a.get_function())})
            entry["spatial_transform"] = axes
            entry["spatial_transform_note"] = "rotation1..3 then translation1..3, each along its axis by function(coordinates)"
        joints.append(entry)
    bs = model.getBodySet()
    for i in range(bs.getSize()):
        b = bs.get(i)
        inertia = b.getInertia()
        wraps = b.getWrapObjectSet()
        parent, joint = parent_of.get(b.getName(), (None, None))
        bodies.append({"name": b.getName(), "mass": b.getMass(), "mass_center": vec(b.getMassCenter()),
                       "inertia_xx_yy_zz_xy_xz_yz": vec(inertia.getMoments()) + vec(inertia.getProducts()),
                       "parent": parent, "joint": joint, "wrap_objects": [wraps.get(k).getName() for k in range(wraps.getSize())]})
    constraints = []
    for i in range(cs.getSize()):
        c = osim.CoordinateCouplerConstraint.safeDownCast(cs.get(i))
        if c is None:
            continue
        indep = c.getIndependentCoordinateNames()
        constraints.append({"name": c.getName(), "type": c.getConcreteClassName(), "enforced": c.get_isEnforced(),
                            "independent_coordinates": [indep.get(k) for k in range(indep.getSize())],
                            "dependent_coordinate": c.getDependentCoordinateName(), "scale_factor": pd(c, "scale_factor"),
                            "function": function_json(c.getFunction()), "meaning": "dependent = scale_factor * function(independent)"})
    wrap_objects, ground_wraps = [], []
    frames = [model.getGround()] + [bs.get(i) for i in range(bs.getSize())]
    for frame in frames:
        set_ = frame.getWrapObjectSet()
        for k in range(set_.getSize()):
            w = set_.get(k)
            if frame.getName() == "ground":
                ground_wraps.append(w.getName())
            entry = {"name": w.getName(), "type": w.getConcreteClassName(), "frame": frame.getName(), "active": w.get_active(),
                     "xyz_body_rotation": vec(w.get_xyz_body_rotation()), "translation": vec(w.get_translation()), "quadrant": w.get_quadrant()}
            kind = w.getConcreteClassName()
            if kind == "WrapSphere":
                entry["radius"] = pd(w, "radius")
            elif kind == "WrapCylinder":
                entry["radius"], entry["length"] = pd(w, "radius"), pd(w, "length")
            elif kind == "WrapEllipsoid":
                entry["dimensions"] = [float(x) for x in w.getPropertyByName("dimensions").toString().strip("()").split()]
            elif kind == "WrapTorus":
                entry["inner_radius"], entry["outer_radius"] = pd(w, "inner_radius"), pd(w, "outer_radius")
            wrap_objects.append(entry)
    muscles = []
    point_counts, wrap_uses, with_wrapping = {}, 0, 0
    for i in range(m.muscles.getSize()):
        mu = m.muscles.get(i)
        mil = osim.Millard2012EquilibriumMuscle.safeDownCast(mu)
        path = osim.GeometryPath.safeDownCast(mu.getPath()) if hasattr(mu, "getPath") else mu.getGeometryPath()
        pps = path.getPathPointSet()
        points, by_type = [], {}
        for k in range(pps.getSize()):
            p = pps.get(k)
            kind = p.getConcreteClassName()
            by_type[kind] = by_type.get(kind, 0) + 1
            point_counts[kind] = point_counts.get(kind, 0) + 1
            entry = {"name": p.getName(), "type": kind, "body": p.getParentFrame().getName()}
            if kind == "PathPoint":
                entry["location"] = vec(osim.PathPoint.safeDownCast(p).get_location())
            elif kind == "ConditionalPathPoint":
                c = osim.ConditionalPathPoint.safeDownCast(p)
                entry["location"] = vec(c.get_location())
                entry["coordinate"] = c.getCoordinate().getName()
                entry["active_range"] = [c.get_range(0), c.get_range(1)]
                entry["note"] = "point is part of the path only while coordinate is inside active_range (rad)"
            elif kind == "MovingPathPoint":
                mp = osim.MovingPathPoint.safeDownCast(p)
                for axis, coord, fn in (("x", mp.getXCoordinate, mp.get_x_location), ("y", mp.getYCoordinate, mp.get_y_location), ("z", mp.getZCoordinate, mp.get_z_location)):
                    entry[f"{axis}_coordinate"] = coord().getName()
                    entry[f"{axis}_location"] = function_json(fn())
            points.append(entry)
        ws = path.getWrapSet()
        wraps = []
        for k in range(ws.getSize()):
            w = ws.get(k)
            wraps.append({"wrap_object": w.getWrapObjectName(), "method": w.getMethodName(), "range": [float(w.get_range(0)), float(w.get_range(1))]})
        wrap_uses += len(wraps)
        with_wrapping += 1 if wraps else 0
        curves = {}
        if mil is not None:
            a, v, p_, t = mil.getActiveForceLengthCurve(), mil.getForceVelocityCurve(), mil.getFiberForceLengthCurve(), mil.getTendonForceLengthCurve()
            curves = {
                "ActiveForceLengthCurve": {"name": a.getName(), "min_norm_active_fiber_length": a.get_min_norm_active_fiber_length(), "transition_norm_fiber_length": a.get_transition_norm_fiber_length(),
                                           "max_norm_active_fiber_length": a.get_max_norm_active_fiber_length(), "shallow_ascending_slope": a.get_shallow_ascending_slope(), "minimum_value": a.get_minimum_value()},
                "ForceVelocityCurve": {"name": v.getName(), "concentric_slope_at_vmax": v.get_concentric_slope_at_vmax(), "concentric_slope_near_vmax": v.get_concentric_slope_near_vmax(),
                                       "isometric_slope": v.get_isometric_slope(), "eccentric_slope_at_vmax": v.get_eccentric_slope_at_vmax(), "eccentric_slope_near_vmax": v.get_eccentric_slope_near_vmax(),
                                       "max_eccentric_velocity_force_multiplier": v.get_max_eccentric_velocity_force_multiplier()},
                "FiberForceLengthCurve": {"name": p_.getName(), "strain_at_zero_force": p_.get_strain_at_zero_force(), "strain_at_one_norm_force": p_.get_strain_at_one_norm_force(),
                                          "stiffness_at_low_force": p_.get_stiffness_at_low_force(), "stiffness_at_one_norm_force": p_.get_stiffness_at_one_norm_force(), "curviness": p_.get_curviness()},
                "TendonForceLengthCurve": {"name": t.getName(), "strain_at_one_norm_force": t.get_strain_at_one_norm_force(), "stiffness_at_one_norm_force": t.get_stiffness_at_one_norm_force(),
                                           "norm_force_at_toe_end": t.get_norm_force_at_toe_end(), "curviness": t.get_curviness()},
            }
        scalars = {"appliesForce": mu.get_appliesForce(), "max_isometric_force": mu.getMaxIsometricForce(), "optimal_fiber_length": mu.getOptimalFiberLength(),
                   "tendon_slack_length": mu.getTendonSlackLength(), "pennation_angle_at_optimal": mu.getPennationAngleAtOptimalFiberLength(),
                   "max_contraction_velocity": mu.getMaxContractionVelocity(), "ignore_tendon_compliance": mu.get_ignore_tendon_compliance(),
                   "ignore_activation_dynamics": mu.get_ignore_activation_dynamics()}
        if mil is not None:
            scalars["default_activation"] = mil.get_default_activation()
            scalars["minimum_activation"] = mil.get_minimum_activation()
        muscles.append({"name": mu.getName(), "class": mu.getConcreteClassName(), "max_isometric_force": mu.getMaxIsometricForce(),
                        "optimal_fiber_length": mu.getOptimalFiberLength(), "tendon_slack_length": mu.getTendonSlackLength(),
                        "pennation_angle_at_optimal": mu.getPennationAngleAtOptimalFiberLength(), "max_contraction_velocity": mu.getMaxContractionVelocity(),
                        "num_path_points": pps.getSize(), "num_path_points_by_type": by_type, "path_points": points, "path_wraps": wraps,
                        "length_at_default_pose": mu.getLength(state), "all_scalar_properties": scalars, "curves": curves})
    others, other_counts = [], {}
    fs = model.getForceSet()
    for i in range(fs.getSize()):
        f = fs.get(i)
        kind = f.getConcreteClassName()
        if osim.Muscle.safeDownCast(f) is not None:
            continue
        other_counts[kind] = other_counts.get(kind, 0) + 1
        entry = {"type": kind, "name": f.getName()}
        for k in range(f.getNumProperties()):
            prop = f.getPropertyByIndex(k)
            kind_of = prop.getTypeName()
            if kind_of == "double" and prop.size() == 1:
                entry[prop.getName()] = osim.PropertyHelper.getValueDouble(prop, 0)
            elif kind_of == "bool" and prop.size() == 1:
                entry[prop.getName()] = osim.PropertyHelper.getValueBool(prop, 0)
            else:  # objects (the ligaments' paths and curves) as OpenSim's text of them
                entry[prop.getName()] = property_value(prop.toString())
        others.append(entry)
    by_type = {}
    for w in wrap_objects:
        by_type[w["type"]] = by_type.get(w["type"], 0) + 1
    gravity = vec(model.getGravity())
    return {"model_file": model_file, "model_name": model.getName(), "opensim_version": osim.GetVersion(),
            "credits": model.get_credits(), "publications": model.get_publications(), "gravity": gravity,
            "units": {"length": "m", "force": "N", "mass": "kg", "angle": "rad"}, "ground_wrap_objects": ground_wraps,
            "counts": {"bodies": bs.getSize(), "joints": js.getSize(), "coordinates": len(m.names), "free_coordinates": len(FREE),
                       "dependent_coordinates": len(m.couplers), "constraints": len(constraints), "muscles": len(muscles), "wrap_objects": len(wrap_objects),
                       "wrap_objects_by_type": by_type, "path_wrap_uses": wrap_uses, "path_points_by_type": point_counts,
                       "muscles_with_wrapping": with_wrapping, "other_forces": other_counts},
            "free_coordinates": FREE, "coordinates": coords, "bodies": bodies, "joints": joints, "constraints": constraints,
            "wrap_objects": wrap_objects, "muscles": muscles, "other_forces": others, "generated_by": "tools/reference/opensim_mobl_arms.py", "sweeps": SWEEPS}


def poses(m):
    out = []
    names = [m.muscles.get(i).getName() for i in range(m.muscles.getSize())]
    bs = m.model.getBodySet()
    for sweep, index, angle in m.poses():
        q = m.set_free(m.sweep_free(sweep, angle))
        transforms = {}
        for i in range(bs.getSize()):
            b = bs.get(i)
            x = b.getTransformInGround(m.state)
            R = x.R()
            transforms[b.getName()] = {"p": vec(x.p()), "R": [[R.get(r, c) for c in range(3)] for r in range(3)]}
        lengths = {n: m.muscles.get(i).getLength(m.state) for i, n in enumerate(names)}
        out.append({"sweep": sweep["sweep"], "coordinate": sweep["coordinate"], "index": index, "angle_deg": angle,
                    "coordinates_rad": q, "body_transforms_in_ground": transforms, "muscle_lengths_m": lengths})
    return out


def moment_arms(m, out_dir, h=1e-5):
    names = [m.muscles.get(i).getName() for i in range(m.muscles.getSize())]
    sweep_rows, matrix_rows = [], []
    for sweep, index, angle in m.poses():
        free = m.sweep_free(sweep, angle)
        m.set_free(free)
        base = [m.muscles.get(i).getLength(m.state) for i in range(len(names))]
        arms = {c: [m.muscles.get(i).computeMomentArm(m.state, m.coords.get(c)) for i in range(len(names))] for c in FREE}
        fd, kink = {}, {}
        for c in FREE:
            plus = m.lengths({**free, c: free[c] + h})
            minus = m.lengths({**free, c: free[c] - h})
            fd[c] = [-(p - q) / (2 * h) for p, q in zip(plus, minus)]
            kink[c] = [int(abs((p - b) / h - (b - q) / h) > 1e-3) for p, q, b in zip(plus, minus, base)]
        for i, n in enumerate(names):
            c = sweep["coordinate"]
            sweep_rows.append(f"{sweep['sweep']},{c},{angle:.6f},{n},{base[i]:.9e},{arms[c][i]:.9e},{fd[c][i]:.9e},{kink[c][i]}")
            for c in FREE:
                matrix_rows.append(f"{sweep['sweep']},{angle:.6f},{n},{c},{arms[c][i]:.9e},{fd[c][i]:.9e}")
    # Rows end with \r\n, as the committed tables (written by csv.writer) do.
    with open(os.path.join(out_dir, "mobl_arms_moment_arms.csv"), "w", newline="") as f:
        f.write("\r\n".join(["sweep,coordinate,angle_deg,muscle,length_m,moment_arm_m,moment_arm_fd_m,fd_kink"] + sweep_rows) + "\r\n")
    with open(os.path.join(out_dir, "mobl_arms_moment_arm_matrix.csv"), "w", newline="") as f:
        f.write("\r\n".join(["sweep,angle_deg,muscle,coordinate,moment_arm_m,moment_arm_fd_m"] + matrix_rows) + "\r\n")


def mass_matrix(m, free):
    """G^T M G at free-coordinate values `free` (M from calcM, permuted to coordinate order), and G."""
    model, state = m.model, m.state
    n = len(m.names)
    q = m.set_free(free)
    G = np.zeros((n, len(FREE)))
    for j, c in enumerate(FREE):
        G[m.names.index(c), j] = 1.0
    for dep, indep, scale, f in m.couplers:
        G[m.names.index(dep), FREE.index(indep)] = scale * f.calcDerivative(osim.StdVectorInt([0]), osim.Vector(1, q[indep]))
    model.realizeDynamics(state)
    Mm = osim.Matrix()
    model.getMatterSubsystem().calcM(state, Mm)
    M_mob = np.array([[Mm.get(r, c) for c in range(n)] for r in range(n)])
    # Mobility order of the coordinates: (body index, q index within its mobilizer).
    mob = sorted(range(n), key=lambda k: (int(m.coords.get(m.names[k]).getBodyIndex()), int(m.coords.get(m.names[k]).getMobilizerQIndex())))
    perm = [mob.index(k) for k in range(n)]
    M = M_mob[np.ix_(perm, perm)]
    return G.T @ M @ G, G, q, perm


def without_forces(m):
    for i in range(m.model.getForceSet().getSize()):
        m.model.getForceSet().get(i).set_appliesForce(False)
    m.state = m.model.initSystem()
    return m


def dynamics(m, model_file, osim_path, h=1e-6):
    bare = Mobl(osim_path)
    for name in PHANTOMS:
        b = bare.model.getBodySet().get(name)
        b.setMass(0.0)
        b.setInertia(osim.Inertia(0.0, 0.0, 0.0, 0.0, 0.0, 0.0))
    without_forces(bare)
    phantom_bodies = []
    for name in PHANTOMS:
        b = m.model.getBodySet().get(name)
        phantom_bodies.append({"name": name, "mass": b.getMass(), "inertia_xx_yy_zz_xy_xz_yz": vec(b.getInertia().getMoments()) + vec(b.getInertia().getProducts())})
    model, state = m.model, m.state
    without_forces(m)
    state = m.state
    bs = model.getBodySet()
    n = len(m.names)
    gvec = np.array(vec(model.getGravity()))
    poses_out = []

    def com_potential(free, skip=()):
        m.set_free(free)
        v = 0.0
        for i in range(bs.getSize()):
            b = bs.get(i)
            if b.getName() in skip:
                continue
            com = np.array(vec(b.findStationLocationInGround(state, b.getMassCenter())))
            v += b.getMass() * float(-gvec @ com)
        return v

    for sweep, index, angle in m.poses():
        free = m.sweep_free(sweep, angle)
        Mfree, G, q, perm = mass_matrix(m, free)
        M_bare, _, _, _ = mass_matrix(bare, free)
        grav = []
        for c in FREE:
            plus = com_potential({**free, c: free[c] + h})
            minus = com_potential({**free, c: free[c] - h})
            grav.append((plus - minus) / (2 * h))
        grav_np = []
        for c in FREE:
            plus = com_potential({**free, c: free[c] + h}, PHANTOMS)
            minus = com_potential({**free, c: free[c] - h}, PHANTOMS)
            grav_np.append((plus - minus) / (2 * h))
        m.set_free(free)
        ids = osim.InverseDynamicsSolver(model)
        model.realizeVelocity(state)
        tau = ids.solve(state, osim.Vector(state.getNU(), 0.0))
        tau_mob = np.array([tau.get(k) for k in range(n)])
        tau_id = G.T @ tau_mob[perm]
        poses_out.append({"sweep": sweep["sweep"], "coordinate": sweep["coordinate"], "index": index, "angle_deg": angle,
                          "coordinates_rad": q, "G": G.tolist(), "mass_matrix": Mfree.tolist(), "gravity_torque": grav,
                          "gravity_torque_opensim_id": tau_id.tolist(), "mass_matrix_without_phantoms": M_bare.tolist(),
                          "gravity_torque_without_phantoms": grav_np, "mass_matrix_eigenvalues": np.linalg.eigvalsh(Mfree).tolist()})
    return {"note": "OpenSim 4.6 rigid-body dynamics of MoBL-ARMS in the reduced space of the 7 free coordinates; see tests/data/reference/README.md",
            "opensim_version": osim.GetVersion(), "model_file": model_file, "gravity": vec(model.getGravity()), "free_coordinates": FREE,
            "all_coordinates": m.names, "phantom_bodies": phantom_bodies, "poses": poses_out}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("osim")
    ap.add_argument("out_dir")
    ap.add_argument("--only", default="summary,poses,moment_arms,matrix,dynamics")
    args = ap.parse_args()
    only = set(args.only.split(","))
    os.makedirs(args.out_dir, exist_ok=True)
    model_file = "shared/models/mobl_arms/MOBL_ARMS_fixed_41.osim"
    if "summary" in only:
        with open(os.path.join(args.out_dir, "mobl_arms_summary.json"), "w") as f:
            json.dump(summary(Mobl(args.osim), model_file), f, indent=2)
    if "poses" in only:
        with open(os.path.join(args.out_dir, "mobl_arms_poses.json"), "w") as f:
            json.dump(poses(Mobl(args.osim)), f, indent=0)
    if only & {"moment_arms", "matrix"}:
        moment_arms(Mobl(args.osim), args.out_dir)
    if "dynamics" in only:
        with open(os.path.join(args.out_dir, "mobl_arms_dynamics.json"), "w") as f:
            json.dump(dynamics(Mobl(args.osim), model_file, args.osim), f, indent=1)


if __name__ == "__main__":
    main()
