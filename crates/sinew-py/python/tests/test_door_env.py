"""The living-lab door environment: Gymnasium's checker, seeding, the door opening under the
muscles that sweep the arm, the rewards it documents, and clear errors for bad calls."""
import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import sinew
from sinew.envs import DoorEnv

PECTORALIS = ("PECM1", "PECM2", "PECM3")


def sweep_action(env, level=0.6):
    """Pectoralis major at ``level``, every other muscle at 0.05."""
    names = env.unwrapped.lab.muscle_names
    action = np.full(len(names), 0.05)
    action[[names.index(m) for m in PECTORALIS]] = level
    return action


def test_door_passes_the_env_checker_with_and_without_images():
    check_env(DoorEnv())
    # Made through the registry, the checker also tries the other render mode.
    check_env(gym.make("sinew/Door-v0", render_mode="rgb_array").unwrapped)
    env = gym.make("sinew/Door-v0")
    observation, info = env.reset(seed=3)
    assert observation.shape == env.observation_space.shape == (73,)
    assert env.action_space.shape == (50,)
    # The grasp formed at reset: the hand holds the closed door's handle.
    assert observation[-1] == 1.0 and info["holding"] and info["opening"] == pytest.approx(0.0, abs=1e-9)


def test_the_same_seed_gives_the_same_episode():
    def episode(seed):
        env = DoorEnv()
        first, _ = env.reset(seed=seed)
        rng = np.random.default_rng(seed)
        total = 0.0
        for _ in range(20):
            observation, reward, terminated, truncated, _ = env.step(rng.uniform(0, 0.3, 50))
            total += reward
        return first, observation, total

    a, b, c = episode(5), episode(5), episode(6)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1]) and a[2] == b[2]
    assert not np.array_equal(a[0], c[0])


def test_pectoralis_major_slides_the_door_open_and_the_reward_counts_centimetres():
    env = DoorEnv(effort=0.0)
    env.reset(seed=0)
    action = sweep_action(env)
    total, opening = 0.0, 0.0
    for _ in range(100):  # 1 s
        observation, reward, terminated, truncated, info = env.step(action)
        total += reward
        opening = info["opening"]
        if terminated:
            break
    # Alone at 0.6, the three heads of pectoralis major sweep the hand across the body: the
    # door slides well past its 5 mm latch (0.29 m in 1 s from the unperturbed pose).
    assert opening > 0.15, opening
    assert info["holding"]
    # With no effort term the return is the opening in centimetres (rounding only).
    assert total == pytest.approx(100.0 * opening, rel=1e-9)
    # The handle's load cell reads the pull across the opening direction.
    assert np.all(np.isfinite(info["handle_force"])) and np.linalg.norm(info["handle_force"]) > 1.0


def test_relaxed_muscles_leave_the_door_shut_and_effort_costs():
    env = DoorEnv()
    env.reset(seed=0)
    for _ in range(30):
        _, reward, terminated, truncated, info = env.step(np.zeros(50))
    assert abs(info["opening"]) < 0.005  # still latched: the latch lets go after 5 mm
    env.reset(seed=0)
    _, still, *_ = env.step(np.zeros(50))
    env.reset(seed=0)
    _, full, *_ = env.step(np.ones(50))
    # Full excitation costs effort * mean(1) = 0.1 more in the first step (the door has not
    # moved yet within 10 ms: activations rise over 10 ms or more).
    assert full < still


def test_reaching_the_goal_terminates_with_success():
    env = DoorEnv(goal=0.02)
    env.reset(seed=0)
    action = sweep_action(env)
    for step in range(100):
        _, _, terminated, truncated, info = env.step(action)
        if terminated:
            break
    assert terminated and info["is_success"] and info["opening"] >= 0.02


def test_bad_calls_raise_clear_errors():
    env = DoorEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(3))
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros((5, 10)))
    bad = np.full(50, 0.1)
    bad[7] = np.nan
    with pytest.raises(ValueError, match="non-finite"):
        env.step(bad)
    with pytest.raises(ValueError, match="render_mode"):
        DoorEnv(render_mode="human")
    with pytest.raises(ValueError, match="goal"):
        DoorEnv(goal=-1.0)
    lab = env.unwrapped.lab
    with pytest.raises(ValueError, match="no door named"):
        lab.door_opening("gate")
    with pytest.raises(ValueError, match="50 expected"):
        lab.step(np.zeros(4))
    with pytest.raises(ValueError, match="cannot read"):
        sinew.Lab("no/such/scenario.ron")
    with pytest.raises(ValueError, match=r"\(n, 3\)"):
        lab.to_world(np.zeros((2, 2)))
    # The environment still works after all that.
    env.step(np.zeros(50))
