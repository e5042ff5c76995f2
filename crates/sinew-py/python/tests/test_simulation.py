"""The Python API of sinew: state as NumPy arrays, stepping, forces, and clear errors."""
import threading

import numpy as np
import pytest

import sinew


def test_the_default_model_and_its_names():
    sim = sinew.Simulation()
    assert sim.muscle_count == 50 == len(sim.muscle_names)
    assert sim.coordinate_names == ["elv_angle", "shoulder_elv", "shoulder_rot", "elbow_flexion", "pro_sup", "deviation", "flexion"]
    assert "hand" in sim.body_names
    assert set(sinew.models) == {"mobl_arms", "arm26"}
    assert sinew.Simulation("arm26").muscle_count == 6


def test_stepping_moves_time_and_muscles():
    sim = sinew.Simulation()
    sim.set_excitations(np.full(sim.muscle_count, 0.3))
    sim.step(100)
    assert sim.time == pytest.approx(0.1, abs=1e-12)
    # Activation rises towards 0.3 with a 10 ms time constant (the article's Eq. 9).
    assert np.all(sim.activations > 0.25) and np.all(sim.activations <= 0.3)
    assert sim.coordinates.shape == (7,) and sim.speeds.shape == (7,)
    assert sim.muscle_forces.shape == (50,) and np.all(np.isfinite(sim.muscle_forces))
    poses = sim.body_poses()
    assert poses.shape == (11, 7)
    assert np.allclose(np.linalg.norm(poses[:, 3:], axis=1), 1.0)


def test_a_force_on_the_hand_moves_the_arm():
    still, pushed = sinew.Simulation(), sinew.Simulation()
    pushed.apply_force("hand", [0.0, 40.0, 0.0])
    still.step(50)
    pushed.step(50)
    assert not np.allclose(still.coordinates, pushed.coordinates)
    pushed.clear_forces()


def test_same_inputs_give_the_same_numbers():
    runs = []
    for _ in range(2):
        sim = sinew.Simulation()
        for k in range(20):
            sim.set_excitations(0.5 + 0.5 * np.sin(np.arange(50) + k))
            sim.step(5)
        runs.append((sim.coordinates.copy(), sim.muscle_forces.copy()))
    assert np.array_equal(runs[0][0], runs[1][0]) and np.array_equal(runs[0][1], runs[1][1])


def test_the_gil_is_released_while_stepping():
    sim = sinew.Simulation()
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(1)

    counter = threading.Thread(target=count)
    counter.start()
    sim.step(500)  # about 0.1-0.2 s of Rust
    done.set()
    counter.join()
    # A thread that needs the GIL kept running while Rust stepped.
    assert len(ticks) > 1000


def test_bad_calls_raise_clear_errors():
    sim = sinew.Simulation()
    with pytest.raises(ValueError, match="50 expected"):
        sim.set_excitations(np.zeros(3))
    bad = np.full(50, 0.1)
    bad[4] = np.nan
    with pytest.raises(ValueError, match=r"excitations\[4\]"):
        sim.set_excitations(bad)
    with pytest.raises((TypeError, ValueError)):
        sim.set_excitations(np.zeros((5, 10)))
    with pytest.raises(ValueError, match="unknown model"):
        sinew.Simulation("no_such_model")
    with pytest.raises(ValueError, match="no body"):
        sim.apply_force("tail", [0.0, 1.0, 0.0])
    with pytest.raises(ValueError, match="3 values"):
        sim.apply_force("hand", [0.0, 1.0])
    with pytest.raises(ValueError, match="finite"):
        sim.apply_force("hand", [0.0, float("inf"), 0.0])
    with pytest.raises(ValueError, match="positive"):
        sinew.Simulation(dt=-1.0)
    # The simulation still works after all that.
    sim.step(1)
    assert sim.time > 0


def test_a_diverging_simulation_raises_and_keeps_its_last_good_state():
    sim = sinew.Simulation()
    sim.step(1)
    before = sim.coordinates.copy()
    sim.apply_force("hand", [0.0, 1e7, 0.0])
    with pytest.raises(RuntimeError, match="diverged"):
        sim.step(1)
    assert np.array_equal(sim.coordinates, before)


def test_the_length_pid_brings_the_elbow_to_its_target():
    # The article's controller attached from Python: the elbow (others held at their defaults)
    # driven to 60 degrees by the 50 muscles' length errors. Kd 3.333 s/m, the article's 100
    # read per 30 Hz frame (README, Control); after 1.5 s the elbow is within 10 degrees of the
    # target (the step-response experiment settles to about 1 degree; 10 allows gravity's sag
    # with every other joint free).
    sim = sinew.Simulation()
    names = sim.coordinate_names
    target = sim.coordinates.copy()
    elbow = names.index("elbow_flexion")
    target[elbow] = np.radians(60.0)
    sim.set_pid_targets(target, kp=50.0, ki=0.01, kd=3.333)
    sim.step(1500)
    assert abs(np.degrees(sim.coordinates[elbow]) - 60.0) < 10.0, np.degrees(sim.coordinates)
    assert sim.excitations.max() > 0.0
    sim.clear_pid()


def test_pid_targets_are_checked():
    sim = sinew.Simulation()
    with pytest.raises(ValueError, match="free coordinates"):
        sim.set_pid_targets(np.zeros(3))
    bad = sim.coordinates.copy()
    bad[2] = np.nan
    with pytest.raises(ValueError, match="shoulder_rot"):
        sim.set_pid_targets(bad)
    with pytest.raises(ValueError, match="kd"):
        sim.set_pid_targets(sim.coordinates, kd=-1.0)
