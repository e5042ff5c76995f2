"""OpenSim 4.6's muscle paths of Arm26 (tests/data/arm26_opensim_paths.json, read by
tests/arm26_paths.rs): the six muscles at 24 poses (r_shoulder_elev 0/30/60/90 deg x
r_elbow_flex 0..125 deg in 25 deg steps): GeometryPath lengths (getLength), and moment arms as
-dL/dq by central differences (h = 1e-6 rad) of those lengths.

    .venv-opensim/bin/python tools/reference/opensim_arm26_paths.py \
        ../shared/models/arm26/opensim/arm26.osim /tmp/arm26_opensim_paths.json
"""
import json
import math
import sys

import opensim as osim

H = 1e-6


def main(osim_path, out):
    model = osim.Model(osim_path)
    state = model.initSystem()
    coords = model.getCoordinateSet()
    shoulder, elbow = coords.get("r_shoulder_elev"), coords.get("r_elbow_flex")
    muscles = model.getMuscles()

    def lengths(s, e):
        shoulder.setValue(state, s, False)
        elbow.setValue(state, e, False)
        model.realizePosition(state)
        return [muscles.get(i).getGeometryPath().getLength(state) for i in range(muscles.getSize())]

    rows = []
    for s_deg in (0, 30, 60, 90):
        for e_deg in range(0, 126, 25):
            s, e = math.radians(s_deg), math.radians(e_deg)
            base = lengths(s, e)
            ds = [-(p - m) / (2 * H) for p, m in zip(lengths(s + H, e), lengths(s - H, e))]
            de = [-(p - m) / (2 * H) for p, m in zip(lengths(s, e + H), lengths(s, e - H))]
            for i in range(muscles.getSize()):
                rows.append({"r_shoulder_elev_deg": s_deg, "r_elbow_flex_deg": e_deg, "muscle": muscles.get(i).getName(),
                             "length_m": base[i], "moment_arm_shoulder_m": ds[i], "moment_arm_elbow_m": de[i]})
    note = (f"Computed with OpenSim {osim.GetVersion()} (pip opensim==4.6) from ../shared/models/arm26/opensim/arm26.osim: "
            "GeometryPath lengths (getLength) at each pose, and moment arms as -dL/dq by central differences (h = 1e-6 rad) of those lengths.")
    with open(out, "w") as f:
        json.dump({"note": note, "rows": rows}, f, indent=1)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
