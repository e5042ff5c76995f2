"""What OpenSim 4.6 reads of each `.mot` case in crates/sinew-input/tests/data/mot/.

For every case file it opens `opensim.Storage(path)` and `opensim.TimeSeriesTable(path)` and
prints one line: the case, then for each reader either the rows and columns it read (and the
first and last time, and the value of row 41 if there is one) or `refused: <OpenSim's message>`.
The Rust test crates/sinew-input/tests/storage_cases.rs asserts sinew's reader against these
results; its expected file is crates/sinew-input/tests/data/mot/opensim_4.6.txt:

    pip install opensim==4.6
    python tools/opensim_storage_cases.py > crates/sinew-input/tests/data/mot/opensim_4.6.txt
"""

import pathlib
import sys

import opensim

HERE = pathlib.Path(__file__).resolve().parent
CASES = HERE.parent / "crates" / "sinew-input" / "tests" / "data" / "mot"


def one_line(error):
    return " ".join(str(error).split())[:300]


def storage(path):
    try:
        s = opensim.Storage(str(path))
    except Exception as error:  # OpenSim raises RuntimeError with its message
        return f"refused: {one_line(error)}"
    n = s.getSize()
    labels = s.getColumnLabels()
    columns = labels.getSize()
    if n == 0:
        return f"read 0 rows, {columns} columns"
    first, last = s.getFirstTime(), s.getLastTime()
    row = ""
    if n > 40:
        vector = s.getStateVector(40).getData()
        row = ", row 41: " + " ".join(f"{vector.get(k):.6g}" for k in range(vector.getSize()))
    return f"read {n} rows, {columns} columns, time {first:.4g}..{last:.4g}{row}"


def table(path):
    try:
        t = opensim.TimeSeriesTable(str(path))
    except Exception as error:
        return f"refused: {one_line(error)}"
    n = t.getNumRows()
    columns = t.getNumColumns()
    if n == 0:
        return f"read 0 rows, {columns} columns (+ time)"
    times = t.getIndependentColumn()
    row = ""
    if n > 40:
        r = t.getRowAtIndex(40)
        row = ", row 41: " + " ".join(f"{r[k]:.6g}" for k in range(columns))
    return f"read {n} rows, {columns} columns (+ time), time {times[0]:.4g}..{times[n - 1]:.4g}{row}"


def main():
    # OpenSim logs its warnings to stdout; keep them off the results.
    opensim.Logger.setLevelString("Off")
    for path in sorted(CASES.glob("*.mot")):
        print(f"{path.stem}\n  Storage:         {storage(path)}\n  TimeSeriesTable: {table(path)}")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
