"""The Gymnasium environment passes Gymnasium's checker, is seeded, and refuses bad actions;
the vectorised simulation steps several people on threads and gives the same numbers."""
import time

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import sinew
from sinew.envs import ReachEnv


def test_reach_passes_the_env_checker():
    check_env(ReachEnv())
    check_env(gym.make("sinew/Reach-v0", render_mode="rgb_array").unwrapped)
    env = gym.make("sinew/Reach-v0")
    observation, info = env.reset(seed=3)
    assert observation.shape == env.observation_space.shape


def test_the_same_seed_gives_the_same_episode():
    def episode(seed):
        env = ReachEnv()
        observation, info = env.reset(seed=seed)
        rng = np.random.default_rng(seed)
        total = 0.0
        for _ in range(10):
            observation, reward, terminated, truncated, _ = env.step(rng.uniform(0, 1, 50))
            total += reward
        return info["target"], observation, total

    a, b, c = episode(7), episode(7), episode(8)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1]) and a[2] == b[2]
    assert not np.array_equal(a[0], c[0])


def test_bad_actions_raise():
    env = ReachEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(3))
    with pytest.raises(ValueError, match="non-finite"):
        env.step(np.full(50, np.nan))


def test_vector_simulation_is_deterministic_across_threads():
    actions = np.random.default_rng(1).uniform(0, 1, (4, 50))
    results = []
    for threads in (1, 2):
        vec = sinew.VectorSimulation(4)
        for _ in range(5):
            vec.step(actions, ticks=10, threads=threads)
        results.append(vec.coordinates())
    assert np.array_equal(results[0], results[1])
    with pytest.raises(ValueError, match="shape"):
        sinew.VectorSimulation(2).step(np.zeros((3, 50)))


def test_vector_simulation_speed_on_one_and_two_threads():
    # Measured, not asserted beyond sanity (timing is a benchmark's business; the figure for
    # the README comes from benches/python_steps.py).
    vec = sinew.VectorSimulation(4)
    actions = np.full((4, 50), 0.2)
    rates = {}
    for threads in (1, 2):
        start = time.perf_counter()
        for _ in range(20):
            vec.step(actions, ticks=10, threads=threads)
        rates[threads] = 4 * 20 * 10 / (time.perf_counter() - start)
    print(f"vectorised ticks per second: 1 thread {rates[1]:.0f}, 2 threads {rates[2]:.0f}")
    assert rates[1] > 0 and rates[2] > 0
