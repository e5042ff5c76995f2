"""Compares sinew's and OpenSim's lengths over the continuity sweep and lists the jumps.

Reads the CSVs of examples/continuity_scan.rs (sinew) and tools/opensim_continuity_sweep.py
(OpenSim), same rows and columns; prints every step over 0.5 mm in either, with both sizes and
the two lengths' difference there, then the largest sinew-OpenSim difference per coordinate and
muscle over 1 micrometre. Standard library only.

    python3 tools/compare_continuity.py sinew_sweep.csv opensim_sweep.csv
"""
import csv
import math
import sys

JUMP_M = 5e-4


def load(path):
    with open(path) as f:
        rows = csv.reader(f)
        return next(rows), list(rows)


def main(sinew_path, opensim_path):
    header, sinew = load(sinew_path)
    opensim_header, opensim = load(opensim_path)
    names = header[3:]
    if names != opensim_header[3:] or len(sinew) != len(opensim):
        sys.exit("the two files do not have the same muscles and rows")
    worst = {}
    jumps = []
    for i, (s, o) in enumerate(zip(sinew, opensim)):
        if s[:2] != o[:2] or abs(float(s[2]) - float(o[2])) > 1e-12:
            sys.exit(f"row {i + 2}: the poses differ ({s[:3]} vs {o[:3]})")
        degrees = math.degrees(float(s[2]))
        for m, name in enumerate(names):
            ls, lo = float(s[3 + m]), float(o[3 + m])
            difference = abs(ls - lo)
            key = (s[0], name)
            if not difference <= worst.get(key, (0.0,))[0]:
                worst[key] = (difference, degrees)
            if i > 0 and sinew[i - 1][0] == s[0]:
                js, jo = ls - float(sinew[i - 1][3 + m]), lo - float(opensim[i - 1][3 + m])
                if not (abs(js) <= JUMP_M and abs(jo) <= JUMP_M):
                    jumps.append((s[0], name, degrees, js * 1e3, jo * 1e3, difference * 1e3))
    print(f"{len(jumps)} steps over {JUMP_M * 1e3} mm (coordinate, muscle, deg, sinew mm, OpenSim mm, |sinew - OpenSim| there mm):")
    for jump in jumps:
        print("  %-13s %-8s %7.1f  sinew %+9.3f  OpenSim %+9.3f  difference %.2e" % jump)
    print("largest sinew - OpenSim differences over 1e-6 m (coordinate, muscle):")
    for key, (difference, degrees) in sorted(worst.items(), key=lambda kv: -kv[1][0]):
        if not difference <= 1e-6:
            print(f"  {key}: {difference:.3e} m at {degrees:.1f} deg")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
