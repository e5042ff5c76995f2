#!/usr/bin/env python3
"""Episodes of ``sinew/Door-v0`` on Ray: one actor per worker, each holding its own environment,
episodes handed out by seed; prints one JSON line per episode and a summary line.

The policy is open-loop and seeded (no learning here): the muscles that sweep the arm across the
body (``SWEEP``) at a level drawn per episode, the others at a low level, with per-step noise,
all from ``numpy.random.default_rng(seed)``. With the environment seeded the same way, an
episode's return depends on its seed only, not on the worker that ran it nor on the order.

On this machine (Ray starts a local cluster of ``--workers`` CPUs on 127.0.0.1), from the
repository's root (from ``crates/sinew-py/python`` the source folder ``sinew/``, which lacks the
compiled part, would shadow the installed package in Ray's workers):
    python crates/sinew-py/python/examples/ray_rollouts.py --workers 2 --episodes 8
On a Ray cluster (``ray start --head`` on one machine, ``ray start --address=HEAD:6379`` on the
others, sinew's wheel installed on every one):
    python crates/sinew-py/python/examples/ray_rollouts.py --address auto --workers 16 --episodes 256
"""
import argparse
import json
import os
import time

import gymnasium as gym
import numpy as np
import ray

# Muscles whose excitation sweeps the hand across the body, towards the door's opening side:
# the three heads of pectoralis major (alone at 0.6 they open the door 0.29 m in 1 s).
SWEEP = ("PECM1", "PECM2", "PECM3")


def policy_actions(seed, steps, muscle_names):
    """The open-loop excitations of the episode with ``seed``: ``(steps, muscles)`` in [0, 1]."""
    rng = np.random.default_rng(seed)
    sweep = [muscle_names.index(m) for m in SWEEP if m in muscle_names]
    level = rng.uniform(0.3, 0.7)
    base = np.full(len(muscle_names), 0.05)
    base[sweep] = level
    noise = rng.normal(0.0, 0.02, (steps, len(muscle_names)))
    return np.clip(base + noise, 0.0, 1.0)


def run_episode(env, seed, steps):
    """One episode of at most ``steps`` steps: ``{"seed", "return", "steps", "opening"}``."""
    env.reset(seed=seed)
    actions = policy_actions(seed, steps, env.unwrapped.lab.muscle_names)
    total, taken, info = 0.0, 0, {"opening": 0.0}
    for action in actions:
        _, reward, terminated, truncated, info = env.step(action)
        total += reward
        taken += 1
        if terminated or truncated:
            break
    return {"seed": int(seed), "return": float(total), "steps": taken, "opening": float(info["opening"])}


@ray.remote(num_cpus=1)
class RolloutWorker:
    """A Ray actor with its own ``sinew/Door-v0``."""

    def __init__(self, max_steps):
        import sinew  # noqa: F401  (registers the environments in the worker process)

        self.env = gym.make("sinew/Door-v0", max_steps=max_steps, max_episode_steps=max_steps)
        self.max_steps = max_steps

    def episode(self, seed):
        """Runs the episode of ``seed``."""
        return run_episode(self.env, seed, self.max_steps)


def rollouts(seeds, workers=2, steps=100):
    """Runs one episode per seed on ``workers`` actors of an already started Ray; returns the
    episodes' results in the order of ``seeds``."""
    if workers < 1:
        raise ValueError(f"workers must be at least 1, got {workers}")
    actors = [RolloutWorker.remote(steps) for _ in range(workers)]
    futures = [actors[k % workers].episode.remote(seed) for k, seed in enumerate(seeds)]
    results = ray.get(futures)
    for actor in actors:
        ray.kill(actor)
    return results


def start_local_ray(cpus):
    """Starts a Ray of ``cpus`` CPUs on this machine, on the loopback address only, with no
    dashboard and no usage reporting."""
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    ray.init(num_cpus=cpus, include_dashboard=False, _node_ip_address="127.0.0.1")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--address", default=None, help="a Ray cluster's address ('auto' finds a local head); default: start a local Ray")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--episodes", type=int, default=8)
    ap.add_argument("--steps", type=int, default=100, help="steps per episode (10 ms each)")
    a = ap.parse_args()
    if a.address is None:
        start_local_ray(a.workers)
    else:
        ray.init(address=a.address)
    started = time.perf_counter()
    results = rollouts(range(a.episodes), a.workers, a.steps)
    wall = time.perf_counter() - started
    for r in results:
        print(json.dumps(r))
    steps = sum(r["steps"] for r in results)
    returns = [r["return"] for r in results]
    print(json.dumps({"episodes": len(results), "workers": a.workers, "mean_return": float(np.mean(returns)), "env_steps": steps, "wall_s": round(wall, 2), "env_steps_per_s": round(steps / wall, 1)}))
    ray.shutdown()


if __name__ == "__main__":
    main()
