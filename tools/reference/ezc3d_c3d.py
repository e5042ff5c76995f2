"""ezc3d's reading of C3D files, the reference for sinew's C3D reader (crates/sinew-input/src/c3d).

    python3 -m venv .venv-ezc3d && .venv-ezc3d/bin/pip install ezc3d==1.7.2 c3d==0.6.0 numpy
    .venv-ezc3d/bin/python tools/reference/ezc3d_c3d.py from-trc crates/sinew-ik/tests/data/marker_ik/trial.trc crates/sinew-ik/tests/data/marker_ik/trial.c3d
    # the committed sample (an ezc3d-written file) and its table:
    .venv-ezc3d/bin/python tools/reference/ezc3d_c3d.py sample crates/sinew-input/tests/data/c3d/ezc3d_sample.c3d
    .venv-ezc3d/bin/python tools/reference/ezc3d_c3d.py tables crates/sinew-input/tests/data/c3d crates/sinew-input/tests/data/c3d/*.c3d
    # real files (not committed, see crates/sinew-input/tests/data/c3d/README.md):
    .venv-ezc3d/bin/python tools/reference/ezc3d_c3d.py tables "$SINEW_C3D_DIR" "$SINEW_C3D_DIR"/*.c3d

`tables OUT_DIR FILE...` writes OUT_DIR/<stem>.ezc3d.json for each file: what ezc3d reads of it -
the header's first frame (1-based) and frame count, POINT:RATE, POINT:UNITS (first entry),
POINT:SCALE, the point labels (LABELS, LABELS2, ...), every point's X, Y, Z in the file's units
per frame (null where ezc3d gives NaN: an invalid point), ANALOG:RATE, the analog labels and
units, and every analog channel's samples as ezc3d scales them ((raw - |OFFSET|) * SCALE *
GEN_SCALE); and each valid point's residual in the file's units as py-c3d 0.6.0 (`c3d` on PyPI)
reads it (`residuals_pyc3d`, null where it is invalid): ezc3d reads the fourth word's bytes
otherwise (for reals, the float's bits as two 16-bit words; for integers, residual and camera
bytes swapped), where py-c3d and sinew follow the C3D manual (low byte times |POINT:SCALE|; a
real's integer part). Numbers are written with Python's repr (they read back to the same double).

`from-trc IN.trc OUT.c3d` writes a .trc's markers (its units, rate and labels; a missing marker
invalid) as a C3D file with ezc3d's writer (reals, Intel): the IK trial as a lab would hand it in
(crates/sinew-ik/tests/data/marker_ik/trial.c3d from trial.trc).

`sample OUT.c3d` writes a small file with ezc3d's writer (Intel, reals): 4 markers, 200 frames at
100 Hz, known smooth motion in mm, marker 3 invalid (NaN) in frames 10-14 (0-based), and 3 analog
channels at 1000 Hz (10 sub-frames): an 80 Hz "EMG" burst over 0.8-1.4 s (0.05 of it elsewhere),
a ramp and a rounded cosine. ezc3d writes samples as given, ANALOG:SCALE 1, OFFSET 0 (its writer
divides by the scale it writes, so it cannot make a file whose raw values need scaling: the
scales and offsets of real files are checked on those).
"""
import json
import math
import os
import sys

import ezc3d
import numpy as np


def continued(group, name):
    """The values of group[name], group[name + '2'], ... concatenated."""
    values = list(group[name]["value"]) if name in group else []
    k = 2
    while f"{name}{k}" in group:
        values += list(group[f"{name}{k}"]["value"])
        k += 1
    return values


def number(x):
    x = float(x)
    return None if math.isnan(x) else x


def table(path):
    c3d = ezc3d.c3d(path)
    parameters = c3d["parameters"]
    point = parameters["POINT"]
    points = c3d["data"]["points"]
    n_points, frames = points.shape[1], points.shape[2]
    units = [u for u in point["UNITS"]["value"] if u.strip()] if "UNITS" in point else []
    out = {
        "file": os.path.basename(path),
        "ezc3d": ezc3d.__version__ if hasattr(ezc3d, "__version__") else "",
        "first_frame": int(c3d["header"]["points"]["first_frame"]) + 1,
        "frames": int(frames),
        "point_rate": float(point["RATE"]["value"][0]),
        "point_units": units[0].strip() if units else "",
        "point_scale": float(point["SCALE"]["value"][0]),
        "markers": [s.strip() for s in continued(point, "LABELS")][:n_points],
        "points": [
            [None if np.isnan(points[0, p, f]) else [float(points[a, p, f]) for a in range(3)] for p in range(n_points)]
            for f in range(frames)
        ],
    }
    analog = parameters.get("ANALOG", {})
    analogs = c3d["data"]["analogs"]
    channels = analogs.shape[1]
    out["analog_rate"] = float(analog["RATE"]["value"][0]) if channels else 0.0
    out["analog_labels"] = [s.strip() for s in continued(analog, "LABELS")][:channels]
    out["analog_units"] = [s.strip() for s in continued(analog, "UNITS")][:channels]
    out["analogs"] = [[number(v) for v in analogs[0, c, :]] for c in range(channels)]
    try:
        out["residuals_pyc3d"] = pyc3d_residuals(path)
    except Exception as error:  # py-c3d cannot read some files; the table says why
        out["pyc3d_error"] = f"{type(error).__name__}: {error}"
    return out


def pyc3d_residuals(path):
    """Each frame's residuals as py-c3d reads them (None where it marks the point invalid)."""
    import c3d as pyc3d
    import warnings

    with open(path, "rb") as handle, warnings.catch_warnings():
        warnings.simplefilter("ignore")
        reader = pyc3d.Reader(handle)
        return [[None if r < 0 else float(r) for r in points[:, 3]] for _, points, _ in reader.read_frames()]


def sample(path):
    c3d = ezc3d.c3d()
    frames, markers, rate, sub = 200, 4, 100.0, 10
    t = np.arange(frames) / rate
    points = np.ones((4, markers, frames))
    for m in range(markers):
        points[0, m] = 100.0 * (m + 1) + 20.0 * np.sin(2 * np.pi * t)
        points[1, m] = -50.0 * m + 5.0 * np.cos(3 * np.pi * t)
        points[2, m] = 1000.0 + 10.0 * m * t
    points[:3, 2, 10:15] = np.nan
    c3d["parameters"]["POINT"]["RATE"]["value"] = [rate]
    c3d["parameters"]["POINT"]["LABELS"]["value"] = ("R.Shoulder", "R.Elbow.Lateral", "R.Wrist", "R.Hand")
    c3d["parameters"]["POINT"]["UNITS"]["value"] = ("mm",)
    c3d["data"]["points"] = points
    n = frames * sub
    ts = np.arange(n) / (rate * sub)
    burst = np.where((ts > 0.8) & (ts < 1.4), 1.0, 0.05)
    raw = np.vstack([burst * np.sin(2 * np.pi * 80 * ts), 10.0 + 100.0 * ts, -4.0 + np.round(1000 * np.cos(2 * np.pi * 3 * ts))])
    c3d["parameters"]["ANALOG"]["RATE"]["value"] = [rate * sub]
    c3d["parameters"]["ANALOG"]["LABELS"]["value"] = ("EMG1", "Force.Fz", "Voltage.3")
    c3d["parameters"]["ANALOG"]["UNITS"]["value"] = ("V", "N", "mV")
    c3d["data"]["analogs"] = raw.reshape(1, 3, n)
    c3d.write(path)


def from_trc(trc_path, path):
    with open(trc_path) as f:
        lines = [line.rstrip("\n").split("\t") for line in f]
    keys, values = [k for k in lines[1] if k], [v for v in lines[2] if v]
    header = dict(zip(keys, values))
    markers = [m for m in lines[3][2:] if m]
    rows = [r for r in lines[5:] if any(c.strip() for c in r)]
    points = np.ones((4, len(markers), len(rows)))
    for f, row in enumerate(rows):
        for m in range(len(markers)):
            cells = row[2 + 3 * m:5 + 3 * m]
            points[:3, m, f] = [float(c) if c.strip() else np.nan for c in cells]
    c3d = ezc3d.c3d()
    c3d["parameters"]["POINT"]["RATE"]["value"] = [float(header["DataRate"])]
    c3d["parameters"]["POINT"]["LABELS"]["value"] = tuple(markers)
    c3d["parameters"]["POINT"]["UNITS"]["value"] = (header["Units"],)
    c3d["data"]["points"] = points
    c3d.write(path)


def main():
    if len(sys.argv) == 4 and sys.argv[1] == "from-trc":
        from_trc(sys.argv[2], sys.argv[3])
    elif len(sys.argv) >= 3 and sys.argv[1] == "sample":
        sample(sys.argv[2])
    elif len(sys.argv) >= 4 and sys.argv[1] == "tables":
        out_dir = sys.argv[2]
        for path in sys.argv[3:]:
            stem = os.path.splitext(os.path.basename(path))[0]
            with open(os.path.join(out_dir, f"{stem}.ezc3d.json"), "w") as f:
                json.dump(table(path), f, separators=(",", ":"))
            print("wrote", os.path.join(out_dir, f"{stem}.ezc3d.json"))
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
