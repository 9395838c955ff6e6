"""The read-only arrays the frozen problem, hook and state dataclasses of the engine hold."""

import numpy as np


def readonly(array: np.ndarray) -> np.ndarray:
    """``array`` itself, marked read-only (so a frozen dataclass stays frozen)."""
    array.flags.writeable = False
    return array


def real_array(values, *, name: str, shape: tuple[int, ...] | None = None,
               ndim: int | None = None) -> np.ndarray:
    """A read-only float copy of ``values``, finite, of ``shape`` or of ``ndim`` dimensions.

    With ``ndim``, fewer dimensions are padded in front (``np.array(ndmin=ndim)``).

    Raises
    ------
    ValueError
        Naming ``name``: the shape or the number of dimensions is not the one asked
        for, or an entry is NaN or Inf.
    """
    array = np.array(values, dtype=float, ndmin=ndim or 0)
    if shape is not None and array.shape != shape:
        raise ValueError(f"{name} must have shape {shape}, got {array.shape}")
    if ndim is not None and array.ndim != ndim:
        raise ValueError(f"{name} must be a {ndim}-D array, got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite; it contains NaN or Inf")
    return readonly(array)
