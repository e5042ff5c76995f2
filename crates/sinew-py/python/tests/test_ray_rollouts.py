"""examples/ray_rollouts.py on a local Ray of 2 CPUs: 2 workers, 4 episodes; the returns are
finite and each depends on its seed only (not on the worker nor the order)."""
import importlib.util
import math
import os
from pathlib import Path

import pytest

ray = pytest.importorskip("ray", reason="Ray is not installed (.ci/run installs it)")

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "ray_rollouts.py"


def load_example():
    spec = importlib.util.spec_from_file_location("ray_rollouts", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_rollouts_on_two_workers_are_finite_and_seeded():
    example = load_example()
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    # On the loopback address only; the workers import the example as a module.
    ray.init(num_cpus=2, include_dashboard=False, _node_ip_address="127.0.0.1", runtime_env={"py_modules": [str(EXAMPLE)]})
    try:
        forward = example.rollouts([0, 1, 2, 3], workers=2, steps=30)
        backward = example.rollouts([3, 2, 1, 0], workers=2, steps=30)
    finally:
        ray.shutdown()
    assert [r["seed"] for r in forward] == [0, 1, 2, 3]
    assert all(math.isfinite(r["return"]) and r["steps"] == 30 for r in forward)
    by_seed = {r["seed"]: r for r in backward}
    # Seed 0 ran on worker 0 first, then on worker 1 last: the same episode to the bit.
    assert all(by_seed[r["seed"]] == r for r in forward)
    assert len({r["return"] for r in forward}) == 4
    # The pectoralis sweep opens the door in each (positive progress outweighs the effort).
    assert all(r["opening"] > 0.0 and r["return"] > 0.0 for r in forward), forward
