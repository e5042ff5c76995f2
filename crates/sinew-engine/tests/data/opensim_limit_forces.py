"""Writes opensim_limit_forces.json: OpenSim 4.6's CoordinateLimitForce::calcLimitForce for every
limit force of MoBL-ARMS at five values (below the range, just inside, mid-range, above, far above)
and two speeds of its coordinate. Rows: [force name, q (rad), qdot (rad/s), force (N m)].

Run: python -m venv v && v/bin/pip install opensim==4.6 && v/bin/python opensim_limit_forces.py
(from this folder, with ../shared beside the repository)."""
import json
import opensim as osim

model = osim.Model('../../../../../shared/models/mobl_arms/MOBL_ARMS_fixed_41.osim')
state = model.initSystem()
forces = model.getForceSet()
rows = []
for name, coordinate, values in [("shoulder_elv_ligaments", "shoulder_elv", [0.3, 0.5, 0.6, 1.0, 2.7, 3.0])]:
    force = osim.CoordinateLimitForce.safeDownCast(forces.get(name))
    c = model.getCoordinateSet().get(coordinate)
    for q in values:
        for qdot in [0.0, 0.7]:
            c.setValue(state, q, False)
            c.setSpeedValue(state, qdot)
            model.realizeVelocity(state)
            rows.append((name, q, qdot, force.calcLimitForce(state)))
for i in range(forces.getSize()):
    force = osim.CoordinateLimitForce.safeDownCast(forces.get(i))
    if force is None:
        continue
    c = model.getCoordinateSet().get(force.get_coordinate())
    for q in [c.getRangeMin() - 0.2, c.getRangeMin() + 0.01, 0.5 * (c.getRangeMin() + c.getRangeMax()), c.getRangeMax() + 0.1, 4.0]:
        for qdot in [0.0, -1.3]:
            c.setValue(state, q, False)
            c.setSpeedValue(state, qdot)
            model.realizeVelocity(state)
            rows.append((force.getName(), q, qdot, force.calcLimitForce(state)))
json.dump(rows, open('opensim_limit_forces.json', 'w'), indent=0)
