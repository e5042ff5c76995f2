"""Gymnasium environments on sinew.

``ReachEnv`` (``sinew/Reach-v0``): drive MoBL-ARMS's 50 muscles to bring the hand to a target.

- action: ``Box(0, 1, (50,))``, the muscles' excitations, held for one environment step of
  ``ticks`` engine ticks (10 ms by default);
- observation: ``Box(-inf, inf, (67,))``: the 7 free coordinates (rad), their 7 speeds (rad/s),
  the 50 activations, and the hand-to-target vector (3, m, model frame);
- reward: minus the hand-to-target distance (m) minus ``0.001 * mean(excitation**2)``;
- an episode ends (``terminated``) when the hand is within 2 cm of the target, and is truncated
  after ``max_steps`` steps; a diverged simulation ends it with reward -10;
- ``reset(seed=...)`` draws the target uniformly in a box in front of the shoulder reachable by
  the arm (the same seed gives the same targets and, the engine being deterministic, the same
  trajectories);
- ``render()``: with ``render_mode="rgb_array"`` an RGB image (``uint8``, 240 x 480 x 3) of the
  arm from behind and from above (``sinew.render``), the target a green disc; with
  ``render_mode=None`` it returns ``None``.

``DoorEnv`` (``sinew/Door-v0``), the living lab's sliding door: see ``sinew.door_env``.
"""
import gymnasium as gym
import numpy as np

from ._native import Simulation
from .actions import checked_excitations
from .render import Canvas

# What the reach image shows (model frame, m): [x, y, z] ranges.
REACH_VIEW = [[-0.3, 0.7], [-0.8, 0.3], [-0.3, 0.7]]
TARGET_COLOUR = np.array([20, 160, 60], dtype=np.uint8)

# Targets in the model frame (x forward, y up, z right; the thorax's origin), metres.
TARGET_LOW = np.array([0.25, -0.35, 0.10])
TARGET_HIGH = np.array([0.45, 0.05, 0.35])


class ReachEnv(gym.Env):
    """Bring the hand to a target with the 50 muscles."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 100}

    def __init__(self, ticks=10, max_steps=200, model="mobl_arms", render_mode=None):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.render_mode = render_mode
        self.sim = Simulation(model)
        self.ticks, self.max_steps = ticks, max_steps
        self.muscles = self.sim.muscle_count
        self.start = self.sim.coordinates.copy()
        self.action_space = gym.spaces.Box(0.0, 1.0, (self.muscles,), dtype=np.float64)
        size = 2 * len(self.start) + self.muscles + 3
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (size,), dtype=np.float64)
        self.target = np.zeros(3)
        self.steps = 0

    def _observation(self):
        offset = self.target - np.asarray(self.sim.hand_position())
        return np.concatenate([self.sim.coordinates, self.sim.speeds, self.sim.activations, offset])

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.sim.reset(self.start)
        self.target = self.np_random.uniform(TARGET_LOW, TARGET_HIGH)
        self.steps = 0
        return self._observation(), {"target": self.target.copy()}

    def step(self, action):
        self.sim.set_excitations(checked_excitations(action, self.muscles))
        self.steps += 1
        try:
            self.sim.step(self.ticks)
        except RuntimeError as error:  # diverged: the state is the last good one
            return self._observation(), -10.0, True, False, {"error": str(error)}
        distance = float(np.linalg.norm(self.target - np.asarray(self.sim.hand_position())))
        reward = -distance - 0.001 * float(np.mean(action**2))
        terminated = distance < 0.02
        truncated = self.steps >= self.max_steps
        return self._observation(), reward, terminated, truncated, {"distance": distance}

    def render(self):
        if self.render_mode is None:
            return None
        canvas = Canvas(REACH_VIEW)
        canvas.trunk()
        canvas.arm(self.sim.bone_segments(), self.sim.muscle_paths(), self.sim.activations)
        canvas.point(self.target, TARGET_COLOUR, radius=4)
        return canvas.image


from .door_env import DoorEnv  # noqa: E402  (registered below beside ReachEnv)

gym.register(id="sinew/Reach-v0", entry_point="sinew.envs:ReachEnv", max_episode_steps=200)
gym.register(id="sinew/Door-v0", entry_point="sinew.envs:DoorEnv", max_episode_steps=300)
