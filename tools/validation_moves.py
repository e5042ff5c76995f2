#!/usr/bin/env python3
"""Per-move figures of a `sinew run assets/scenarios/validation.ron` run: each move's peak
against its target, the mean activation of the muscles that work in it, and each muscle
pair-group's co-contraction.

Co-contraction index (after Falconer and Winter 1985, on activations instead of EMG):
    CI = 2 * min(I_a, I_b) / (I_a + I_b) * 100 %,
with I the time integral of each group's mean activation over the move: the group that works
less is taken as the antagonist (in the kickback, with the upper arm only 30 degrees behind the
trunk, gravity extends the elbow and the flexors lower the bar: they do the work). 0 % is no
antagonist work, 100 % equal work of both groups.

Usage: python3 tools/validation_moves.py runs/validation
"""

import csv
import sys
from pathlib import Path

# (name, start s, end s, coordinate that peaks, its target peak deg, agonists, antagonists)
MOVES = [
    ("hammer curl", 0.0, 3.0, "elbow_flexion", 115.0,
     ["BIClong", "BICshort", "BRA", "BRD"], ["TRIlong", "TRIlat", "TRImed", "ANC"]),
    ("front raise", 3.0, 6.0, "shoulder_elv", 85.0,
     ["DELT1", "PECM1", "CORB"], ["DELT3", "LAT1", "LAT2", "LAT3", "TMAJ"]),
    ("side raise", 7.0, 9.7, "shoulder_elv", 85.0,
     ["DELT1", "DELT2", "SUPSP"], ["PECM2", "PECM3", "LAT1", "LAT2", "LAT3", "TMAJ"]),
    ("back lift", 10.7, 13.4, "shoulder_elv", 45.0,
     ["DELT3", "LAT1", "LAT2", "LAT3", "TMAJ", "TRIlong"], ["DELT1", "PECM1", "CORB"]),
    ("triceps kickback", 13.4, 16.4, "elbow_flexion", 10.0,
     ["TRIlong", "TRIlat", "TRImed", "ANC"], ["BIClong", "BICshort", "BRA", "BRD"]),
]


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return [{k: float(v) for k, v in row.items()} for row in rows]


def integral(rows, muscles, start, end):
    """Time integral of the group's mean activation over [start, end] (trapezoids)."""
    total, last = 0.0, None
    for row in rows:
        t = row["time"]
        if t < start or t > end:
            continue
        value = sum(row[f"{m}.activation"] for m in muscles) / len(muscles)
        if last is not None:
            total += 0.5 * (value + last[1]) * (t - last[0])
        last = (t, value)
    return total


def main(run):
    run = Path(run)
    coordinates = read(run / "coordinates.csv")
    muscles = read(run / "muscles.csv")
    print("| move | peak coordinate | target (deg) | reached (deg) | group A mean activation | group B mean activation | co-contraction |")
    print("|---|---|---|---|---|---|---|")
    for name, start, end, coordinate, target, agonists, antagonists in MOVES:
        window = [r for r in coordinates if start <= r["time"] <= end]
        # The extreme in the direction of the move: the largest, or the smallest for the kickback.
        values = [r[coordinate] for r in window]
        reached = min(values) if target < 50 and coordinate == "elbow_flexion" else max(values)
        duration = end - start
        ag = integral(muscles, agonists, start, end)
        ant = integral(muscles, antagonists, start, end)
        ci = 200.0 * min(ag, ant) / (ag + ant) if ag + ant > 0 else 0.0
        print(f"| {name} | {coordinate} | {target:.0f} | {reached:.1f} | {ag / duration:.3f} ({', '.join(agonists)}) | {ant / duration:.3f} | {ci:.0f}% |")
    start, end = 7.0, 9.7
    each = ", ".join(f"{m} {integral(muscles, [m], start, end) / (end - start):.3f}" for m in ["DELT1", "DELT2", "DELT3", "SUPSP"])
    print(f"\nside raise, mean activation per muscle: {each}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
