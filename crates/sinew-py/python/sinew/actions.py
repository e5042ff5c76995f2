"""Checking the environments' actions (muscle excitations)."""

import numpy as np


def checked_excitations(action, muscles):
    """`action` as a float64 array of `muscles` excitations clipped to [0, 1]; a wrong shape or a
    non-finite value raises ValueError."""
    action = np.asarray(action, dtype=np.float64)
    if action.shape != (muscles,):
        raise ValueError(f"action must have shape ({muscles},), got {action.shape}")
    if not np.all(np.isfinite(action)):
        raise ValueError("action has non-finite values")
    return np.clip(action, 0.0, 1.0)
