"""OpenSim 4.6's muscle lengths over issue 3's continuity sweep, as CSV.

Each free coordinate of MoBL-ARMS over its whole range in 0.1 degree steps
(q = low + (high - low) * k / n, as tests/path_continuity.rs and examples/continuity_scan.rs do),
the other free coordinates at their defaults, each coupled coordinate set from its
CoordinateCouplerConstraint's function (OpenSim's assemble() is not used: it moves the free
coordinates, shoulder_rot -90 deg by 1e-5 rad). Columns coordinate,k,q_rad,<muscle>... (m).
About 4 minutes.

    pip install opensim==4.6
    python tools/opensim_continuity_sweep.py ../shared/models/mobl_arms/MOBL_ARMS_fixed_41.osim opensim_sweep.csv
"""
import math
import sys

import opensim as osim

FREE = ["elv_angle", "shoulder_elv", "shoulder_rot", "elbow_flexion", "pro_sup", "deviation", "flexion"]


def main(model_path, out_path):
    model = osim.Model(model_path)
    state = model.initSystem()
    coordinates = model.getCoordinateSet()
    couplers = []
    for i in range(model.getConstraintSet().getSize()):
        coupler = osim.CoordinateCouplerConstraint.safeDownCast(model.getConstraintSet().get(i))
        if coupler is None:
            continue
        names = coupler.getIndependentCoordinateNames()
        couplers.append((coupler.getDependentCoordinateName(), [names.get(j) for j in range(names.getSize())], coupler.getFunction()))

    def set_pose(values):
        for name, value in values.items():
            coordinates.get(name).setValue(state, value, False)
        for _ in range(3):  # couplers may depend on coupled coordinates
            for dependent, independent, function in couplers:
                x = osim.Vector(len(independent), 0.0)
                for j, name in enumerate(independent):
                    x.set(j, coordinates.get(name).getValue(state))
                coordinates.get(dependent).setValue(state, function.calcValue(x), False)
        model.realizePosition(state)

    muscles = model.getMuscles()
    names = [muscles.get(i).getName() for i in range(muscles.getSize())]
    defaults = {name: coordinates.get(name).getDefaultValue() for name in FREE}
    with open(out_path, "w") as out:
        out.write("coordinate,k,q_rad," + ",".join(names) + "\n")
        for name in FREE:
            coordinate = coordinates.get(name)
            low, high = coordinate.getRangeMin(), coordinate.getRangeMax()
            steps = round(math.degrees(high - low) / 0.1)
            for k in range(steps + 1):
                q = low + (high - low) * k / steps
                pose = dict(defaults)
                pose[name] = q
                set_pose(pose)
                out.write(f"{name},{k},{q!r}," + ",".join(repr(muscles.get(i).getLength(state)) for i in range(len(names))) + "\n")
            print(f"{name}: {steps + 1} steps", file=sys.stderr, flush=True)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
