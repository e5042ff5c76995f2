"""sinew: real-time upper-limb musculoskeletal simulation.

`Simulation` and `VectorSimulation` are the Rust engine (PyO3); `Lab` steps a living-lab
scenario's room with it; `ScenarioRun` follows a scenario's motion with its controller, tick by
tick, and `run` runs one whole, both as `sinew run` does; `sinew.envs` holds the Gymnasium environments, registered as
``sinew/Reach-v0`` and ``sinew/Door-v0``; `sinew.render` draws them.
"""
from ._native import Lab, ScenarioRun, Simulation, VectorSimulation, __version__, models, run
from . import envs, render

__all__ = ["Lab", "ScenarioRun", "Simulation", "VectorSimulation", "__version__", "models", "run", "envs", "render"]
