"""A small software renderer for sinew's environments: two orthographic views side by side,
drawn with NumPy into an RGB ``uint8`` image.

- left, **from behind**: the world's ``z`` to the right, ``y`` up (the person faces ``+x``, away
  from the viewer);
- right, **from above**: ``z`` to the right, ``x`` up the image (forward).

Both views have the same scale (pixels per metre), so lengths compare across them. The trunk is
a schematic grey outline (a box below the model frame's origin, not the model's geometry);
bones are dark segments between the origins of jointed bodies; each muscle is its path's nodes joined by
straight segments (a wrap's arc is drawn as its chord), coloured from blue (activation 0) to
red (activation 1); boxes (door panels) are filled rectangles, outlines thin rectangles, points
(hand, handle, target) discs. No depth test: things are drawn in the order they are asked for
(the environments draw boxes, then muscles, bones over them, then points).
"""
import functools

import numpy as np

BACKGROUND = np.array([246, 244, 238], dtype=np.uint8)
BONE = np.array([50, 50, 50], dtype=np.uint8)
RELAXED = np.array([40, 90, 210], dtype=np.float64)
ACTIVE = np.array([225, 35, 25], dtype=np.float64)
TRUNK = np.array([170, 170, 170], dtype=np.uint8)
# The trunk's schematic box in the model frame (m): below and behind the sternoclavicular origin.
TRUNK_CORNERS = np.array([[x, y, z] for x in (-0.18, 0.02) for y in (-0.45, 0.02) for z in (-0.15, 0.15)])
# The two views: which world axes go right and up in each (x 0, y 1, z 2).
VIEWS = ((2, 1), (2, 0))


def activation_colour(activation):
    """The colour of a muscle at ``activation`` in [0, 1]: blue to red, linearly."""
    a = float(np.clip(activation, 0.0, 1.0))
    return ((1.0 - a) * RELAXED + a * ACTIVE).astype(np.uint8)


@functools.lru_cache(maxsize=None)
def _disc(radius):
    """Pixel offsets (k, 2) of a disc of ``radius`` pixels."""
    span = np.arange(-radius, radius + 1)
    dx, dy = np.meshgrid(span, span)
    inside = (dx * dx + dy * dy) <= radius * radius + radius
    return np.stack([dx[inside], dy[inside]], axis=1)


class Canvas:
    """An image of two views of the world box ``bounds`` (``[[xmin, xmax], [ymin, ymax],
    [zmin, zmax]]``, metres), each ``size`` pixels square."""

    def __init__(self, bounds, size=240):
        self.bounds = np.asarray(bounds, dtype=np.float64)
        if self.bounds.shape != (3, 2) or np.any(self.bounds[:, 1] <= self.bounds[:, 0]):
            raise ValueError(f"bounds must be 3 rows of [low, high] with low < high, got {bounds!r}")
        if int(size) < 16:
            raise ValueError(f"an image needs at least 16 pixels a side, got {size}")
        self.size = int(size)
        spans = [self.bounds[axis, 1] - self.bounds[axis, 0] for view in VIEWS for axis in view]
        self.scale = (self.size - 4) / max(spans)  # pixels per metre, one for both views
        self.image = np.empty((self.size, 2 * self.size, 3), dtype=np.uint8)
        self.image[:] = BACKGROUND
        self.image[:, self.size - 1 : self.size + 1] = BONE  # the divider

    def _pixels(self, points, view):
        """Pixel (column, row) of world ``points`` (n, 3) in view ``view`` (0 or 1)."""
        right, up = VIEWS[view]
        points = np.atleast_2d(np.asarray(points, dtype=np.float64))
        low = self.bounds[[right, up], 0]
        high = self.bounds[[right, up], 1]
        centre = (low + high) / 2.0
        column = self.size / 2.0 + (points[:, right] - centre[0]) * self.scale + view * self.size
        row = self.size / 2.0 - (points[:, up] - centre[1]) * self.scale
        return np.stack([column, row], axis=1)

    def _stamp(self, pixels, colour, radius, view):
        """Colours discs of ``radius`` pixels at ``pixels`` (n, 2), clipped to view ``view``."""
        if len(pixels) == 0:
            return
        offsets = _disc(int(max(radius, 0)))
        covered = (np.rint(pixels).astype(np.int64)[:, None, :] + offsets[None, :, :]).reshape(-1, 2)
        c, w = covered[:, 0], covered[:, 1]
        keep = (c >= view * self.size) & (c < (view + 1) * self.size) & (w >= 0) & (w < self.size)
        self.image[w[keep], c[keep]] = colour

    def polyline(self, points, colour, radius=1):
        """Segments joining ``points`` (n, 3) in order, ``radius`` pixels thick, in both views."""
        points = np.asarray(points, dtype=np.float64)
        if len(points) < 2 or not np.all(np.isfinite(points)):
            return
        for view in (0, 1):
            ends = self._pixels(points, view)
            starts, steps = ends[:-1], ends[1:] - ends[:-1]
            # About one sample per pixel along each segment, all segments at once.
            counts = np.ceil(np.linalg.norm(steps, axis=1)).astype(np.int64) + 1
            segment = np.repeat(np.arange(len(starts)), counts)
            first = np.cumsum(counts) - counts
            t = (np.arange(counts.sum()) - first[segment]) / np.maximum(counts[segment] - 1, 1)
            self._stamp(starts[segment] + steps[segment] * t[:, None], colour, radius, view)

    def point(self, position, colour, radius=4):
        """A disc of ``radius`` pixels at ``position`` (3,), in both views."""
        position = np.asarray(position, dtype=np.float64)
        if not np.all(np.isfinite(position)):
            return
        for view in (0, 1):
            self._stamp(self._pixels(position, view), colour, radius, view)

    def box(self, centre, half_extents, colour, filled=True):
        """An axis-aligned box (m) as its rectangle in each view, filled or as an outline."""
        centre, half = np.asarray(centre, dtype=np.float64), np.asarray(half_extents, dtype=np.float64)
        for view in (0, 1):
            corners = self._pixels(np.stack([centre - half, centre + half]), view)
            c0, c1 = np.sort(np.rint(corners[:, 0]).astype(np.int64))
            r0, r1 = np.sort(np.rint(corners[:, 1]).astype(np.int64))
            c0, c1 = max(c0, view * self.size), min(c1, (view + 1) * self.size - 1)
            r0, r1 = max(r0, 0), min(r1, self.size - 1)
            if c0 > c1 or r0 > r1:
                continue
            if filled:
                self.image[r0 : r1 + 1, c0 : c1 + 1] = colour
            else:
                self.image[r0 : r1 + 1, [c0, c1]] = colour
                self.image[[r0, r1], c0 : c1 + 1] = colour

    def arm(self, bones, muscle_paths, activations):
        """The skeleton's ``bones`` ((k, 2, 3) segment ends) and the muscles' paths (a list of
        (n, 3) node arrays), coloured by ``activations``."""
        for path, activation in zip(muscle_paths, activations):
            self.polyline(path, activation_colour(activation), radius=1)
        for segment in np.asarray(bones, dtype=np.float64).reshape(-1, 2, 3):
            self.polyline(segment, BONE, radius=1)

    def trunk(self, corners=TRUNK_CORNERS):
        """The trunk's schematic outline: the box around ``corners`` (n, 3; world)."""
        corners = np.asarray(corners, dtype=np.float64)
        low, high = corners.min(axis=0), corners.max(axis=0)
        self.box((low + high) / 2.0, (high - low) / 2.0, TRUNK, filled=False)
