"""render(): an RGB image with render_mode="rgb_array", None without; the image shows
something and changes when the pose does."""
import numpy as np
import pytest

from sinew.envs import DoorEnv, ReachEnv
from sinew.render import BACKGROUND, Canvas, activation_colour


def drawn(image):
    """The number of pixels not of the background."""
    return int(np.count_nonzero(np.any(image != BACKGROUND, axis=2)))


@pytest.mark.parametrize("make", [ReachEnv, DoorEnv])
def test_render_gives_an_image_that_follows_the_pose(make):
    assert make().render() is None
    env = make(render_mode="rgb_array")
    env.reset(seed=1)
    first = env.render()
    assert first.dtype == np.uint8 and first.shape == (240, 480, 3)
    # Not blank: the arm, the trunk (and the door) cover a good share of the image.
    assert drawn(first) > 2000
    action = np.zeros(50)
    action[[8, 9, 10]] = 0.8  # pectoralis major: the arm sweeps across the body
    for _ in range(40):
        env.step(action)
    second = env.render()
    changed = np.count_nonzero(np.any(first != second, axis=2))
    assert changed > 200, changed


def test_muscles_are_coloured_by_activation():
    assert np.array_equal(activation_colour(0.0), [40, 90, 210])
    assert np.array_equal(activation_colour(1.0), [225, 35, 25])
    canvas = Canvas([[-1, 1], [-1, 1], [-1, 1]], size=64)
    canvas.arm(np.zeros((0, 2, 3)), [np.array([[0.0, -0.5, -0.5], [0.0, 0.5, 0.5]])], [1.0])
    red = np.all(canvas.image == activation_colour(1.0), axis=2)
    # The segment shows in both views (left half and right half of the image).
    assert red[:, :64].sum() > 30 and red[:, 64:].sum() > 30


def test_a_canvas_refuses_nonsense():
    with pytest.raises(ValueError, match="bounds"):
        Canvas([[1, 0], [0, 1], [0, 1]])
    with pytest.raises(ValueError, match="16 pixels"):
        Canvas([[0, 1], [0, 1], [0, 1]], size=4)
