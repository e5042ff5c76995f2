"""A motion written by OpenSim 4.6's own Storage writer: Arm26's r_shoulder_elev (0..45 deg,
3 s period) and r_elbow_flex (10..110 deg, 2 s period) over 6 s at 100 Hz, in degrees. Read by
crates/sinew-input/tests/storage.rs (and sinew-cli's track test).

    python3 -m venv .venv-opensim && .venv-opensim/bin/pip install opensim==4.6
    .venv-opensim/bin/python tools/reference/opensim_arm26_reach.py crates/sinew-input/tests/data/arm26_reach.mot

    shoulder(t) = 22.5 (1 - cos(2 pi t / 3)) deg,  elbow(t) = 10 + 50 (1 - cos(2 pi t / 2)) deg
No model file is read: only the writer is OpenSim's.
"""
import math
import sys

import opensim as osim


def main(out):
    storage = osim.Storage()
    storage.setName("arm26_reach")
    labels = osim.ArrayStr()
    for label in ["time", "r_shoulder_elev", "r_elbow_flex"]:
        labels.append(label)
    storage.setColumnLabels(labels)
    for i in range(601):
        t = i / 100.0
        row = osim.ArrayDouble()
        row.append(22.5 * (1.0 - math.cos(2.0 * math.pi * t / 3.0)))
        row.append(10.0 + 50.0 * (1.0 - math.cos(2.0 * math.pi * t / 2.0)))
        storage.append(t, row)
    storage.setInDegrees(True)
    storage.printToFile(out, "w")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "crates/sinew-input/tests/data/arm26_reach.mot")
