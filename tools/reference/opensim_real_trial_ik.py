"""OpenSim 4.6's IK of a real upper-limb marker trial with MoBL-ARMS, the reference for
sinew's marker IK on real data (crates/sinew-ik/tests/real_trial.rs).

    python3 -m venv .venv-opensim && .venv-opensim/bin/pip install opensim==4.6 ezc3d==1.7.2 numpy
    .venv-opensim/bin/python tools/reference/opensim_real_trial_ik.py \
        ../shared/models/mobl_arms/MOBL_ARMS_fixed_41.osim Vicon.c3d OUT_DIR

The trial is `Vicon.c3d` of ezc3d's test files (GPL-3.0, not redistributed here: see
crates/sinew-input/tests/data/c3d/README.md): a Vicon recording of a person ("Daphnee") lifting a
box, 580 frames at 100 Hz, with ISB thorax markers and 19 markers on the right humerus, forearm
and hand. MoBL-ARMS's thorax is its ground, so each frame's markers are expressed in the
thorax frame the ISB defines from STER (IJ), XIPH (PX), T1 (for C7) and T10 (for T8) - origin
moved so that CLAV_SC sits 15 mm in front of the model's sternoclavicular joint - in metres.

The trial's markers are not MoBL-ARMS's, so they are placed on the model (each on the body its
name says: humerus, ulna, radius or hand) by alternating OpenSim IK over every 5th frame with a
least-squares update of each marker's location in its body (the mean of its measured positions
carried into the body frame), from the model's default pose, 40 times: a self-consistent
placement, not an anatomical calibration. The comparison with sinew only needs both to solve the
same problem.

Writes into OUT_DIR: trial.trc (the 19 markers in the model's ground frame, mm; gaps left empty),
model.osim (MoBL-ARMS with those 19 markers instead of its own 10), ik_tasks.xml (all weights 1),
placement.csv (RMS marker error per placement round), and OpenSim's InverseKinematicsTool on
all frames at accuracy 1e-8 and at its default 1e-5: opensim_accuracy_<a>_ik.mot and
_ik_marker_errors.sto.
"""
import argparse
import os

import ezc3d
import numpy as np
import opensim as osim

BODIES = {
    "DELT": "humerus", "ARMl": "humerus", "ARMm": "humerus", "ARMp_up": "humerus", "ARMp_do": "humerus",
    "EPICl": "humerus", "EPICm": "humerus",
    "LARM_elb": "ulna", "STYLu": "ulna",
    "LARMm": "radius", "LARMl": "radius", "LARM_ant": "radius", "STYLr": "radius", "STYLr_up": "radius",
    "WRIST": "hand", "INDEX": "hand", "LASTC": "hand", "MEDH": "hand", "LATH": "hand",
}
PREFIX = "Daphnee:"
ROUNDS = 40


def thorax_frames(points, index):
    """Per frame: the ISB thorax frame (rotation rows X, Y, Z and origin IJ), mm."""
    def marker(name):
        return points[:3, index[PREFIX + name], :].T
    ij, px, c7, t8 = marker("STER"), marker("XIPH"), marker("T1"), marker("T10")
    y = 0.5 * (ij + c7) - 0.5 * (px + t8)
    y /= np.linalg.norm(y, axis=1, keepdims=True)
    z = np.cross(ij - c7, y)
    z /= np.linalg.norm(z, axis=1, keepdims=True)
    x = np.cross(y, z)
    return np.stack([x, y, z], axis=1), ij


def sc_joint(model_path):
    model = osim.Model(model_path)
    state = model.initSystem()
    p = model.getBodySet().get("clavicle").getPositionInGround(state)
    return np.array([p.get(0), p.get(1), p.get(2)])


def trial_markers(c3d_path, model_path):
    """The arm markers in the model's ground frame (m), frames x markers x 3, NaN where missing."""
    c3d = ezc3d.c3d(c3d_path)
    labels = list(c3d["parameters"]["POINT"]["LABELS"]["value"])
    index = {label: k for k, label in enumerate(labels)}
    points = c3d["data"]["points"]
    rotations, origin = thorax_frames(points, index)
    def local(name):
        p = points[:3, index[PREFIX + name], :].T - origin
        return np.einsum("fij,fj->fi", rotations, p) / 1000.0
    shift = sc_joint(model_path) + np.array([0.015, 0.0, 0.0]) - np.nanmean(local("CLAV_SC"), axis=0)
    names = list(BODIES)
    frames = np.stack([local(n) + shift for n in names], axis=1)
    rate = float(c3d["parameters"]["POINT"]["RATE"]["value"][0])
    return names, frames, rate


def write_trc(path, names, times, frames, rate):
    table = osim.TimeSeriesTableVec3()
    table.setColumnLabels(names)
    for t, frame in zip(times, frames):
        table.appendRow(float(t), osim.RowVectorVec3([osim.Vec3(*(p * 1000.0)) for p in frame]))
    table.addTableMetaDataString("DataRate", str(rate))
    table.addTableMetaDataString("Units", "mm")
    osim.TRCFileAdapter.write(table, path)


def model_with_markers(model_path, locations):
    model = osim.Model(model_path)
    model.updMarkerSet().clearAndDestroy()
    model.finalizeFromProperties()
    for name, body in BODIES.items():
        marker = osim.Marker()
        marker.setName(name)
        marker.setParentFrame(model.getBodySet().get(body))
        marker.set_location(osim.Vec3(*locations[name]))
        model.addMarker(marker)
    model.finalizeConnections()
    return model


def place(model_path, names, times, frames, out_dir):
    """Alternating IK and least-squares marker locations; returns the locations and RMS per round."""
    model = osim.Model(model_path)
    state = model.initSystem()
    first = int(np.argmax(np.all(np.isfinite(frames[:, :, 0]), axis=1)))
    locations = {}
    for k, name in enumerate(names):
        body = model.getBodySet().get(BODIES[name])
        p = model.getGround().findStationLocationInAnotherFrame(state, osim.Vec3(*frames[first, k]), body)
        locations[name] = [p.get(0), p.get(1), p.get(2)]
    subset = list(range(0, len(times), 5))
    trc = os.path.join(out_dir, "placement.trc")
    write_trc(trc, names, [times[f] for f in subset], frames[subset], 100.0)
    history = []
    for _ in range(ROUNDS):
        model = model_with_markers(model_path, locations)
        state = model.initSystem()
        weights = osim.SetMarkerWeights()
        for name in names:
            weights.cloneAndAppend(osim.MarkerWeight(name, 1.0))
        reference = osim.MarkersReference(trc, weights)
        solver = osim.InverseKinematicsSolver(model, reference, osim.SimTKArrayCoordinateReference())
        solver.setAccuracy(1e-8)
        sums = {n: np.zeros(3) for n in names}
        counts = {n: 0 for n in names}
        squares, used = 0.0, 0
        for j, f in enumerate(subset):
            state.setTime(times[f])
            if j == 0:
                solver.assemble(state)
            else:
                solver.track(state)
            model.realizePosition(state)
            for k, name in enumerate(names):
                if not np.all(np.isfinite(frames[f, k])):
                    continue
                body = model.getBodySet().get(BODIES[name])
                p = model.getGround().findStationLocationInAnotherFrame(state, osim.Vec3(*frames[f, k]), body)
                sums[name] += [p.get(0), p.get(1), p.get(2)]
                counts[name] += 1
                m = model.getMarkerSet().get(name).getLocationInGround(state)
                squares += np.sum((np.array([m.get(0), m.get(1), m.get(2)]) - frames[f, k]) ** 2)
                used += 1
        history.append(np.sqrt(squares / used))
        locations = {n: list(sums[n] / counts[n]) for n in names}
    return locations, history


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("model")
    parser.add_argument("c3d")
    parser.add_argument("out_dir")
    args = parser.parse_args()
    model_path, c3d_path = os.path.abspath(args.model), os.path.abspath(args.c3d)
    os.makedirs(args.out_dir, exist_ok=True)
    os.chdir(args.out_dir)
    names, frames, rate = trial_markers(c3d_path, model_path)
    times = [k / rate for k in range(len(frames))]
    locations, history = place(model_path, names, times, frames, ".")
    with open("placement.csv", "w") as f:
        f.write("round,rms_mm\n")
        for k, rms in enumerate(history):
            f.write(f"{k + 1},{rms * 1000.0:.6f}\n")
    model = model_with_markers(model_path, locations)
    model.printToXML("model.osim")
    write_trc("trial.trc", names, times, frames, rate)
    tasks = osim.IKTaskSet()
    for name in names:
        task = osim.IKMarkerTask()
        task.setName(name)
        task.setApply(True)
        task.setWeight(1.0)
        tasks.cloneAndAppend(task)
    tasks.printToXML("ik_tasks.xml")
    for accuracy in ("1e-5", "1e-8"):
        name = f"opensim_accuracy_{accuracy}"
        model = osim.Model("model.osim")
        tool = osim.InverseKinematicsTool()
        tool.setName(name)
        tool.setModel(model)
        tool.set_IKTaskSet(osim.IKTaskSet("ik_tasks.xml"))
        tool.setMarkerDataFileName("trial.trc")
        tool.setStartTime(times[0])
        tool.setEndTime(times[-1])
        tool.set_accuracy(float(accuracy))
        tool.set_report_errors(True)
        tool.setResultsDir(".")
        tool.setOutputMotionFileName(f"{name}_ik.mot")
        tool.run()
    print("placement RMS per round (mm):", " ".join(f"{r * 1000:.2f}" for r in history))


if __name__ == "__main__":
    main()
