"""sinew: real-time upper-limb musculoskeletal simulation.

`Simulation` and `VectorSimulation` are the Rust engine (PyO3); `Lab` steps a living-lab
scenario's room with it; `sinew.envs` holds the Gymnasium environments, registered as
``sinew/Reach-v0`` and ``sinew/Door-v0``; `sinew.render` draws them.
"""
from ._native import Lab, Simulation, VectorSimulation, __version__, models
from . import envs, render

__all__ = ["Lab", "Simulation", "VectorSimulation", "__version__", "models", "envs", "render"]
