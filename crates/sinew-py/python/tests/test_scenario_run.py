"""A scenario followed from Python (`sinew.ScenarioRun`, tick by tick) against the same scenario
run whole as `sinew run` runs it (`sinew.run`): one builder and one tick, so the sensors are
the same numbers bit for bit and the coordinates too (both recorded in degrees by the same
conversion: `f64::to_degrees` there, the same product `x * (180/pi)` here, compared with
0 ulp tolerance but for the conversion's one rounding). Bad arguments raise clear errors."""
from pathlib import Path

import numpy as np
import pytest

import sinew

SCENARIOS = Path(__file__).resolve().parents[4] / "assets" / "scenarios"


def follow(scenario, seconds):
    """Ticks `scenario` from Python, sampling as the runner does: sensors once a 30 Hz frame
    (every 33 ticks of 1 ms), coordinates every 10 ms, each after the tick."""
    run = sinew.ScenarioRun(str(SCENARIOS / scenario), duration=seconds)
    sensors, coordinates = [], []
    for tick in range(int(round(seconds / 0.001))):
        run.tick()
        if tick % 33 == 0:
            sensors.append(run.sensors())
        if tick % 10 == 0:
            coordinates.append(np.degrees(run.coordinates))
    return run, sensors, np.array(coordinates)


@pytest.mark.parametrize("scenario,seconds", [("door.ron", 6.0), ("validation.ron", 3.0), ("rt1_bed_40cm.ron", 2.0)])
def test_a_scenario_followed_tick_by_tick_equals_the_whole_run(tmp_path, scenario, seconds):
    whole = sinew.run(str(SCENARIOS / scenario), str(tmp_path / "out"), duration=seconds)
    assert whole["complete"], whole["stopped_because"]
    assert (tmp_path / "out" / "report.md").exists()
    run, sensors, coordinates = follow(scenario, seconds)
    assert len(sensors) == len(whole["sensors"]["time"])
    for label in sensors[0]:
        ours = np.array([row[label] for row in sensors])
        assert np.array_equal(ours, whole["sensors"][label]), label
    names = run.coordinate_names
    assert coordinates.shape == (len(whole["coordinates"]["time"]), len(names))
    for j, name in enumerate(names):
        theirs = whole["coordinates"][name]
        # One rounding apart at most: the degree conversion, not the simulation.
        assert np.all(np.abs(coordinates[:, j] - theirs) <= np.spacing(np.abs(theirs)) * 2), name
    if scenario == "door.ron":
        assert whole["sensors"]["door.position"][-1] > 0.1  # led open from 4.5 s


def test_bad_arguments_are_named():
    with pytest.raises(ValueError, match="duration"):
        sinew.ScenarioRun(str(SCENARIOS / "door.ron"), duration=float("nan"))
    with pytest.raises(ValueError, match="no_such.ron"):
        sinew.ScenarioRun(str(SCENARIOS / "no_such.ron"))
