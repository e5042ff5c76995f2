"""OpenSim 4.6's marker IK references for sinew's MarkerIk (crates/sinew-ik/tests/data/marker_ik/).

    python3 -m venv .venv-opensim && .venv-opensim/bin/pip install opensim==4.6 numpy
    .venv-opensim/bin/python tools/reference/opensim_marker_ik.py \
        ../shared/models/mobl_arms/MOBL_ARMS_fixed_41.osim crates/sinew-ik/tests/data/marker_ik

Writes into OUT_DIR:
- known_poses.csv: 30 seeded poses (numpy default_rng(16)): the 7 free coordinates (deg, 12
  decimals) drawn uniformly over the middle 80% of their ranges, shoulder_elv at least 20 deg
  (at 0 elv_angle and shoulder_rot turn about the same axis: not observable from markers).
- known_poses.trc: MoBL-ARMS's 10 model markers in ground at those poses as OpenSim computes
  them (Marker::getLocationInGround), one frame per pose (t = 0.01 s * index), written by
  OpenSim's TRCFileAdapter in mm.
- trial.trc: a smooth known motion (trial_truth.csv, every free coordinate a sine about its
  range's middle, 1.5 s at 100 Hz, 151 frames) seen through the same markers, plus seeded
  Gaussian noise of 2 mm per axis (default_rng(1616)) on every marker, in mm.
- ik_tasks.xml: the marker weights (OpenSim's IKTaskSet), given to both OpenSim and sinew.
- opensim_accuracy_1e-5_ik.mot, opensim_accuracy_1e-5_ik_marker_errors.sto: OpenSim's
  InverseKinematicsTool on trial.trc with the model, its markers and ik_tasks.xml, at its
  default accuracy 1e-5 (constraints exact), as the tool writes them. Its assembler stops there
  before the optimum: pro_sup, weakly held by the markers, ends up to ~2.5 deg from it.
- opensim_accuracy_1e-8_ik.mot, opensim_accuracy_1e-8_ik_marker_errors.sto: the same at
  accuracy 1e-8, which reaches the optimum (its weighted cost equals sinew's).

OpenSim writes coupled coordinates (MoBL-ARMS's deviation and flexion: Coordinate::MotionType
Coupled) in radians although the .mot says inDegrees=yes, and reads them back so.

The 13 coupled coordinates follow their CoordinateCouplerConstraints exactly (q_dep = scale *
f(q_indep), set directly rather than by assembly), as in opensim_mobl_arms.py.
"""
import argparse
import math
import os

import numpy as np
import opensim as osim

FREE = ["elv_angle", "shoulder_elv", "shoulder_rot", "elbow_flexion", "pro_sup", "deviation", "flexion"]
WEIGHTS = {
    "R.Clavicle": 1.0,
    "C7": 1.0,
    "R.Shoulder": 1.0,
    "R.Bicep": 2.0,
    "R.Elbow.Lateral": 5.0,
    "R.Elbow.Medial": 5.0,
    "R.Forearm": 1.0,
    "R.Radius": 5.0,
    "R.Ulna": 5.0,
    "Handle": 10.0,
}
RATE = 100.0
NOISE_MM = 2.0


class Mobl:
    """The model, its state, its coupled coordinates' functions and its markers."""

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
                scale = osim.PropertyHelper.getValueDouble(c.getPropertyByName("scale_factor"), 0)
                self.couplers.append((c.getDependentCoordinateName(), c.getIndependentCoordinateNames().get(0), scale, c.getFunction()))
        self.markers = self.model.getMarkerSet()
        self.marker_names = [self.markers.get(i).getName() for i in range(self.markers.getSize())]
        self.ranges = {n: (self.coords.get(n).getRangeMin(), self.coords.get(n).getRangeMax()) for n in FREE}

    def set_free(self, free):
        """Sets the free coordinates (dict name -> rad) and the coupled ones from their functions."""
        q = dict(free)
        for dep, indep, scale, f in self.couplers:
            q[dep] = scale * f.calcValue(osim.Vector(1, q[indep]))
        for n in self.names:
            self.coords.get(n).setValue(self.state, q[n], False)
        self.model.realizePosition(self.state)

    def marker_positions(self, free):
        """Each model marker's position in ground (m) at `free`."""
        self.set_free(free)
        out = []
        for n in self.marker_names:
            p = self.markers.get(n).getLocationInGround(self.state)
            out.append([p.get(0), p.get(1), p.get(2)])
        return np.array(out)


def write_trc(path, names, times, positions_m):
    """OpenSim's TRCFileAdapter writes the frames (positions in m) in mm."""
    path = os.path.basename(path) if os.path.dirname(path) in ("", ".") else path
    table = osim.TimeSeriesTableVec3()
    table.setColumnLabels(names)
    for t, frame in zip(times, positions_m):
        row = osim.RowVectorVec3([osim.Vec3(*(p * 1000.0)) for p in frame])
        table.appendRow(float(t), row)
    table.addTableMetaDataString("DataRate", str(RATE))
    table.addTableMetaDataString("Units", "mm")
    osim.TRCFileAdapter.write(table, path)


def write_coordinates_csv(path, times, poses):
    with open(path, "w") as f:
        f.write("time," + ",".join(f"{n}_deg" for n in FREE) + "\n")
        for t, pose in zip(times, poses):
            f.write(f"{t:.4f}," + ",".join(f"{math.degrees(pose[n]):.12f}" for n in FREE) + "\n")


def known_poses(m, out_dir, count=30):
    rng = np.random.default_rng(16)
    poses = []
    for _ in range(count):
        pose = {}
        for n in FREE:
            lo, hi = m.ranges[n]
            lo, hi = lo + 0.1 * (hi - lo), hi - 0.1 * (hi - lo)
            if n == "shoulder_elv":
                lo = max(lo, math.radians(20.0))
            pose[n] = float(rng.uniform(lo, hi))
        poses.append(pose)
    times = [0.01 * k for k in range(count)]
    write_coordinates_csv(os.path.join(out_dir, "known_poses.csv"), times, poses)
    write_trc(os.path.join(out_dir, "known_poses.trc"), m.marker_names, times, [m.marker_positions(p) for p in poses])


def trial_motion(m, t):
    """The trial's known motion: each free coordinate a sine about its range's middle."""
    pose = {}
    for k, n in enumerate(FREE):
        lo, hi = m.ranges[n]
        middle, amplitude = 0.5 * (lo + hi), 0.25 * (hi - lo)
        if n == "shoulder_elv":
            middle, amplitude = math.radians(70.0), math.radians(30.0)
        pose[n] = middle + amplitude * math.sin(2.0 * math.pi * (0.4 + 0.15 * k) * t + 0.7 * k)
    return pose


def trial(m, model_path, out_dir):
    times = [k / RATE for k in range(151)]
    poses = [trial_motion(m, t) for t in times]
    write_coordinates_csv(os.path.join(out_dir, "trial_truth.csv"), times, poses)
    rng = np.random.default_rng(1616)
    frames = [m.marker_positions(p) + rng.normal(0.0, NOISE_MM / 1000.0, (len(m.marker_names), 3)) for p in poses]
    trc = "trial.trc"
    write_trc(trc, m.marker_names, times, frames)

    tasks = osim.IKTaskSet()
    for name in m.marker_names:
        task = osim.IKMarkerTask()
        task.setName(name)
        task.setApply(True)
        task.setWeight(WEIGHTS[name])
        tasks.cloneAndAppend(task)
    tasks.printToXML(os.path.join(out_dir, "ik_tasks.xml"))

    for accuracy in ("1e-5", "1e-8"):
        name = f"opensim_accuracy_{accuracy}"
        model = osim.Model(model_path)  # kept alive while the tool holds it
        tool = osim.InverseKinematicsTool()
        tool.setName(name)
        tool.setModel(model)
        tool.set_IKTaskSet(osim.IKTaskSet(os.path.join(out_dir, "ik_tasks.xml")))
        tool.setMarkerDataFileName(trc)
        tool.setStartTime(times[0])
        tool.setEndTime(times[-1])
        tool.set_accuracy(float(accuracy))
        tool.set_report_errors(True)
        tool.setResultsDir(out_dir)
        tool.setOutputMotionFileName(os.path.join(out_dir, f"{name}_ik.mot"))
        tool.run()


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("model")
    parser.add_argument("out_dir")
    args = parser.parse_args()
    model = os.path.abspath(args.model)
    os.makedirs(args.out_dir, exist_ok=True)
    # Written from inside OUT_DIR, so that the files name each other without a path.
    os.chdir(args.out_dir)
    m = Mobl(model)
    known_poses(m, ".")
    trial(m, model, ".")


if __name__ == "__main__":
    main()
