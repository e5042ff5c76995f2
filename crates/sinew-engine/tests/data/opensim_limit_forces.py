import opensim as osim, math, json
m = osim.Model('/work/shared/models/mobl_arms/MOBL_ARMS_fixed_41.osim')
s = m.initSystem()
fs = m.getForceSet()
out = []
for name, coord, vals in [("shoulder_elv_ligaments","shoulder_elv",[0.3,0.5,0.6,1.0,2.7,3.0]),("elbow_flexion_ligaments" if False else "","",[])]:
    if not name: continue
    f = osim.CoordinateLimitForce.safeDownCast(fs.get(name))
    c = m.getCoordinateSet().get(coord)
    for q in vals:
        for qd in [0.0, 0.7]:
            c.setValue(s, q); c.setSpeedValue(s, qd)
            m.realizeVelocity(s)
            out.append((name, q, qd, f.calcLimitForce(s)))
for i in range(fs.getSize()):
    f = osim.CoordinateLimitForce.safeDownCast(fs.get(i))
    if f is None: continue
    c = m.getCoordinateSet().get(f.get_coordinate())
    for q in [c.getRangeMin()-0.2, c.getRangeMin()+0.01, 0.5*(c.getRangeMin()+c.getRangeMax()), c.getRangeMax()+0.1, 4.0]:
        for qd in [0.0, -1.3]:
            c.setValue(s, q, False); c.setSpeedValue(s, qd)
            m.realizeVelocity(s)
            out.append((f.getName(), q, qd, f.calcLimitForce(s)))
json.dump(out, open('/tmp/clf.json','w'), indent=0)
print(len(out), out[:14])
