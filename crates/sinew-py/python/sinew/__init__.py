"""sinew: real-time upper-limb musculoskeletal simulation.

`Simulation` and `VectorSimulation` are the Rust engine (PyO3); `sinew.envs` holds the
Gymnasium environments, registered as ``sinew/Reach-v0``.
"""
from ._native import Simulation, VectorSimulation, __version__, models
from . import envs

__all__ = ["Simulation", "VectorSimulation", "__version__", "models", "envs"]
