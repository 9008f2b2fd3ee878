"""Shared pieces of the slung environments: action checking, seeding."""

from __future__ import annotations

import numpy as np

_SEED_MAX = 2**63


def check_action(a, shape: tuple, what: str = "action") -> np.ndarray:
    """The action as a C-contiguous float64 array of ``shape``; ValueError naming what was
    expected when its shape or dtype is wrong or a value is NaN or infinite."""
    try:
        arr = np.asarray(a)
    except Exception as e:  # noqa: BLE001 - anything that is not array-like
        raise ValueError(f"{what} must be a float array of shape {shape} (got {a!r})") from e
    if arr.dtype.kind != "f":
        raise ValueError(
            f"{what} must be a float array (float32 or float64) of shape {shape} "
            f"(got dtype {arr.dtype})"
        )
    if arr.shape != tuple(shape):
        raise ValueError(f"{what} must have shape {shape} (got {arr.shape})")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{what} must be finite (got {arr.tolist()})")
    return np.ascontiguousarray(arr, dtype=np.float64)


def seeds_from(rng: np.random.Generator, n: int = 1) -> list[int]:
    """C++ world seeds drawn from the env's generator (Gymnasium's np_random)."""
    return [int(x) for x in rng.integers(0, _SEED_MAX, size=n, dtype=np.uint64)]


def new_rng(seed):
    if seed is None:
        return np.random.default_rng()
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer or None (got {seed!r})")
    return np.random.default_rng(int(seed))


class Seeded:
    """The env's generator, as Gymnasium's ``np_random``: made from entropy on first use,
    replaced by ``reset(seed=...)``."""

    _rng = None

    @property
    def np_random(self) -> np.random.Generator:
        if self._rng is None:
            self._rng = new_rng(None)
        return self._rng
