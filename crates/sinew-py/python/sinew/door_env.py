"""``DoorEnv`` (``sinew/Door-v0``): open the living lab's sliding door with MoBL-ARMS's 50 muscles.

The room, person and start are those of ``assets/scenarios/door_task.ron`` (embedded in the
package): the door of the article's experiment (20 kg, 0.9 m wide, 0.9 m of travel, 15 N of
sliding friction, a 10 N latch that lets go after 5 mm), the person standing still before it with
the hand on its handle; the grasp is a spring-damper (the scenario's defaults) that breaks above
300 N. Each engine tick runs the lab's whole tick (``sinew_lab::Lab::step``): grasp forces on the
hand, the muscle-driven skeleton, the door's reaction and rapier's step.

- **action**: ``Box(0, 1, (50,))``, the muscles' excitations (model order,
  ``env.unwrapped.lab.muscle_names``), held for one environment step of ``ticks`` engine ticks
  of 1 ms (10 ms by default);
- **observation**: ``Box(-inf, inf, (73,))``, in this order: the 7 free coordinates (rad), their
  7 speeds (rad/s), the 50 activations, the hand's position (3, m, world: ``y`` up, the person
  facing ``+x``), the door's opening (m, 0 closed) and its opening speed (m/s), the handle's load
  cell (3, N: ``F_Hx`` along the opening direction, ``F_Hy`` up, ``F_Hz`` = x × y; the force
  the hand applies to the handle), and 1.0 while the hand holds the handle, else 0.0;
- **reward** per step: the door's progress, ``100 * (opening_after - opening_before)`` (one per
  centimetre opened; closing it back costs as much), minus ``effort * mean(action**2)``
  (``effort`` 0.1 by default);
- **terminated** when the door has opened ``goal`` metres (0.3 m by default, a third of its
  travel; ``info["is_success"]`` is then True), when the grasp breaks (the hand has let go:
  nothing more can be done), or when the simulation diverges (reward -10, ``info["error"]``);
  **truncated** after ``max_steps`` steps (300, 3 s);
- ``reset(seed=...)`` starts at rest at the scenario's pose with ``elv_angle``,
  ``shoulder_elv``, ``shoulder_rot`` and ``elbow_flexion`` each moved by a uniform draw in
  ``[-start_noise, start_noise]`` (0.05 rad by default), the handle placed under the hand, the
  door closed and latched; the same seed gives the same episode (the engine and rapier are
  deterministic);
- ``render()``: with ``render_mode="rgb_array"`` an RGB image (``uint8``, 240 x 480 x 3) from
  behind and from above (``sinew.render``): the door panel (brown) over its closed outline
  (grey), the trunk's outline, muscles coloured by activation, bones, the handle (yellow);
  ``None`` otherwise.

``info`` carries ``opening`` (m), ``handle_force`` (N, the load cell) and ``holding``.
"""
import gymnasium as gym
import numpy as np

from ._native import Lab
from .actions import checked_excitations
from .render import TRUNK_CORNERS, Canvas

# What the door image shows (world, m): [x, y, z] ranges.
DOOR_VIEW = [[-0.5, 0.6], [0.6, 1.8], [-1.35, 0.45]]
PANEL = np.array([160, 110, 60], dtype=np.uint8)
DOORWAY = np.array([150, 150, 150], dtype=np.uint8)
HANDLE = np.array([235, 190, 20], dtype=np.uint8)
HAND = np.array([40, 40, 40], dtype=np.uint8)
# The start-pose coordinates that reset() perturbs.
PERTURBED = ("elv_angle", "shoulder_elv", "shoulder_rot", "elbow_flexion")


class DoorEnv(gym.Env):
    """Slide the door open with the 50 muscles, the hand on its handle."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 100}

    def __init__(self, render_mode=None, ticks=10, max_steps=300, goal=0.3, effort=0.1, start_noise=0.05, scenario=None):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        if int(ticks) < 1 or int(max_steps) < 1:
            raise ValueError(f"ticks and max_steps must be at least 1, got {ticks} and {max_steps}")
        if not (np.isfinite(goal) and goal > 0 and np.isfinite(effort) and effort >= 0 and np.isfinite(start_noise) and start_noise >= 0):
            raise ValueError(f"goal must be > 0, effort and start_noise >= 0 (all finite), got {goal}, {effort}, {start_noise}")
        self.render_mode = render_mode
        self.lab = Lab(scenario)
        self.ticks, self.max_steps = int(ticks), int(max_steps)
        self.goal, self.effort, self.start_noise = float(goal), float(effort), float(start_noise)
        self.muscles = self.lab.muscle_count
        names = self.lab.coordinate_names
        self.perturbed = [names.index(name) for name in PERTURBED if name in names]
        self.action_space = gym.spaces.Box(0.0, 1.0, (self.muscles,), dtype=np.float64)
        size = 2 * len(names) + self.muscles + 3 + 2 + 3 + 1
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (size,), dtype=np.float64)
        self.steps = 0
        self.opening = 0.0

    def _handle_force(self):
        sensors = self.lab.sensors()
        return np.array([sensors["door.F_Hx"], sensors["door.F_Hy"], sensors["door.F_Hz"]])

    def _observation(self):
        lab = self.lab
        door = [lab.door_opening(), lab.door_speed()]
        held = [1.0 if lab.holds() else 0.0]
        return np.concatenate([lab.coordinates, lab.speeds, lab.activations, lab.hand_position(), door, self._handle_force(), held])

    def _info(self):
        return {"opening": self.opening, "handle_force": self._handle_force(), "holding": self.lab.holds()}

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        pose = np.array(self.lab.start_pose)
        pose[self.perturbed] += self.np_random.uniform(-self.start_noise, self.start_noise, len(self.perturbed))
        self.lab.reset(pose)
        # One tick with the muscles relaxed forms the grasp (the scenario's grasp starts at t = 0).
        self.lab.step(np.zeros(self.muscles), 1)
        self.steps = 0
        self.opening = self.lab.door_opening()
        return self._observation(), self._info()

    def step(self, action):
        action = checked_excitations(action, self.muscles)
        self.steps += 1
        truncated = self.steps >= self.max_steps
        try:
            self.lab.step(action, self.ticks)
        except RuntimeError as error:  # diverged: the state is the last good one
            info = self._info()
            info["error"] = str(error)
            return self._observation(), -10.0, True, truncated, info
        opening = self.lab.door_opening()
        reward = 100.0 * (opening - self.opening) - self.effort * float(np.mean(action**2))
        self.opening = opening
        success = opening >= self.goal
        terminated = success or not self.lab.holds()
        info = self._info()
        info["is_success"] = success
        return self._observation(), reward, terminated, truncated, info

    def render(self):
        if self.render_mode is None:
            return None
        canvas = Canvas(DOOR_VIEW)
        for door in self.lab.doors():
            canvas.box(door["closed"], door["half_extents"], DOORWAY, filled=False)
            canvas.box(door["centre"], door["half_extents"], PANEL)
        canvas.trunk(self.lab.to_world(TRUNK_CORNERS))
        canvas.arm(self.lab.bone_segments(), self.lab.muscle_paths(), self.lab.activations)
        for door in self.lab.doors():
            if door["handle"] is not None:
                canvas.point(door["handle"], HANDLE, radius=4)
        canvas.point(self.lab.hand_position(), HAND, radius=2)
        return canvas.image
