"""Gymnasium-compatible observation and action spaces for the slung environments.

If :mod:`gymnasium` is importable, this module re-exports ``gymnasium.spaces.Space``,
``Box``, ``Discrete``, ``Dict`` and ``gymnasium.vector.utils.batch_space``, so that the
slung environments interoperate with real Gymnasium code (``isinstance`` checks,
wrappers, vector utilities).

Otherwise it provides its own numpy-only classes with the same constructor
signatures and the same behaviour as Gymnasium 1.x:

* ``Box(low, high, shape=None, dtype=np.float32, seed=None)``
* ``Discrete(n, seed=None, start=0)``
* ``Dict(spaces=None, seed=None, **spaces_kwargs)``
* ``batch_space(space, n=1)``

Random sampling uses a :class:`numpy.random.Generator` (attribute ``np_random``)
built exactly as Gymnasium builds it (``PCG64(SeedSequence(seed))``), so for the same
seed the fallback spaces draw the same samples as Gymnasium's.

``HAVE_GYMNASIUM`` tells which implementation is active.  The numpy-only classes
stay reachable as ``NumpySpace``, ``NumpyBox``, ``NumpyDiscrete``, ``NumpyDict`` and
``numpy_batch_space`` even when Gymnasium is installed.
"""

from __future__ import annotations

import collections.abc
from copy import deepcopy
from typing import Any, Iterator

import numpy as np

__all__ = [
    "HAVE_GYMNASIUM",
    "Space",
    "Box",
    "Discrete",
    "Dict",
    "batch_space",
    "np_random",
]


def np_random(seed: int | None = None) -> tuple[np.random.Generator, int]:
    """Return ``(generator, seed)`` like ``gymnasium.utils.seeding.np_random``.

    The generator is ``Generator(PCG64(SeedSequence(seed)))``; with ``seed=None`` a
    fresh entropy seed is drawn and returned, so the run can be reproduced.

    Raises:
        ValueError: ``seed`` is neither ``None`` nor a non-negative integer.
    """
    if seed is not None and not (
        isinstance(seed, (int, np.integer)) and not isinstance(seed, bool) and seed >= 0
    ):
        raise ValueError(f"Seed must be None or a non-negative integer, actual value: {seed!r}")
    seed_seq = np.random.SeedSequence(None if seed is None else int(seed))
    rng = np.random.Generator(np.random.PCG64(seed_seq))
    return rng, int(seed_seq.entropy)


class Space:
    """Base class of the spaces: a shape, a dtype and a lazily seeded random generator.

    Args:
        shape: shape of the elements, or ``None`` for composite spaces.
        dtype: numpy dtype of the elements, or ``None`` for composite spaces.
        seed: an integer seed, an existing :class:`numpy.random.Generator`, or ``None``
            (then the generator is created from fresh entropy on first use).
    """

    def __init__(self, shape=None, dtype=None, seed: int | np.random.Generator | None = None):
        self._shape = None if shape is None else tuple(shape)
        self.dtype = None if dtype is None else np.dtype(dtype)
        self._np_random: np.random.Generator | None = None
        if seed is not None:
            if isinstance(seed, np.random.Generator):
                self._np_random = seed
            else:
                self.seed(seed)

    @property
    def np_random(self) -> np.random.Generator:
        """The generator used by :meth:`sample` (seeded from entropy if never seeded)."""
        if self._np_random is None:
            self.seed()
        return self._np_random

    @property
    def shape(self) -> tuple[int, ...] | None:
        """Shape of the elements of the space (``None`` for composite spaces)."""
        return self._shape

    def seed(self, seed: int | None = None) -> list[int]:
        """Re-seed the generator; returns ``[seed_used]`` like Gymnasium."""
        self._np_random, used = np_random(seed)
        return [used]

    def sample(self, mask: Any = None) -> Any:
        """Draw a random element of the space."""
        raise NotImplementedError

    def contains(self, x: Any) -> bool:
        """Whether ``x`` is an element of the space."""
        raise NotImplementedError

    def __contains__(self, x: Any) -> bool:
        return self.contains(x)


def _is_float_integer(value: Any) -> bool:
    """True for a python/numpy int or float scalar that is not a bool."""
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool)


def _short_repr(arr: np.ndarray) -> str:
    """The scalar if all entries are equal, else the whole array (as Gymnasium prints)."""
    if arr.size != 0 and np.min(arr) == np.max(arr):
        return str(np.min(arr))
    return str(arr)


class Box(Space):
    """A (possibly unbounded) box in R^n: the product of closed intervals.

    Each interval is ``[a, b]``, ``(-inf, b]``, ``[a, inf)`` or ``(-inf, inf)``.

    Args:
        low: lower bounds, a scalar (broadcast to ``shape``) or an ndarray.
        high: upper bounds, a scalar (broadcast to ``shape``) or an ndarray.
        shape: shape of the elements; if omitted it is taken from ``low`` or
            ``high`` (when an ndarray), else ``(1,)``.
        dtype: integer, floating or bool dtype of the elements (never ``None``).
        seed: see :class:`Space`.

    Raises:
        ValueError, TypeError: inconsistent shapes, NaN bounds, ``low > high``,
            infinite bounds with an unsigned/bool dtype, bounds outside the dtype range.
    """

    def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
        if dtype is None:
            raise ValueError("Box dtype must be explicitly provided, cannot be None.")
        self.dtype = np.dtype(dtype)
        if self.dtype.kind not in ("i", "u", "f", "b"):
            raise ValueError(
                f"Invalid Box dtype ({self.dtype}), must be an integer, floating, or bool dtype"
            )

        if shape is not None:
            if not isinstance(shape, collections.abc.Iterable):
                raise TypeError(f"Expected Box shape to be an iterable, actual type={type(shape)}")
            shape = tuple(shape)
            if not all(isinstance(d, (int, np.integer)) and not isinstance(d, bool) for d in shape):
                raise TypeError(
                    f"Expected all Box shape elements to be integer, actual types="
                    f"{tuple(type(d) for d in shape)}"
                )
            if any(d < 0 for d in shape):
                raise ValueError(f"Expected all Box shape elements to be non-negative, shape={shape}")
            shape = tuple(int(d) for d in shape)
        elif isinstance(low, np.ndarray) and isinstance(high, np.ndarray):
            if low.shape != high.shape:
                raise ValueError(
                    f"Box low.shape and high.shape don't match, low.shape={low.shape}, "
                    f"high.shape={high.shape}"
                )
            shape = low.shape
        elif isinstance(low, np.ndarray):
            shape = low.shape
        elif isinstance(high, np.ndarray):
            shape = high.shape
        elif _is_float_integer(low) and _is_float_integer(high):
            shape = (1,)
        else:
            raise ValueError(
                "Box shape is not specified, therefore inferred from low and high. Expected low "
                f"and high to be np.ndarray, integer, or float. Actual types low={type(low)}, "
                f"high={type(high)}"
            )
        self._shape = tuple(shape)

        if self.dtype.kind == "b":
            dtype_min, dtype_max = 0, 1
        elif self.dtype.kind == "f":
            finfo = np.finfo(self.dtype)
            dtype_min, dtype_max = float(finfo.min), float(finfo.max)
        else:
            iinfo = np.iinfo(self.dtype)
            dtype_min, dtype_max = int(iinfo.min), int(iinfo.max)

        self.low, self.bounded_below = self._cast_bound(low, dtype_min, "low")
        self.high, self.bounded_above = self._cast_bound(high, dtype_max, "high")

        if self.low.shape != self._shape:
            raise ValueError(
                f"Box low.shape doesn't match provided shape, low.shape={self.low.shape}, "
                f"shape={self._shape}"
            )
        if self.high.shape != self._shape:
            raise ValueError(
                f"Box high.shape doesn't match provided shape, high.shape={self.high.shape}, "
                f"shape={self._shape}"
            )
        if np.any(self.low > self.high):
            raise ValueError(
                "Box all low values must be less than or equal to high (some values break "
                f"this), low={self.low}, high={self.high}"
            )
        self.low_repr = _short_repr(self.low)
        self.high_repr = _short_repr(self.high)
        super().__init__(self._shape, self.dtype, seed)

    def _cast_bound(self, bound, dtype_limit, which: str) -> tuple[np.ndarray, np.ndarray]:
        """Cast ``low`` or ``high`` to an ndarray of ``self.dtype``.

        Returns the cast bound and the boolean mask of the finite (bounded) entries.
        Infinite bounds of a signed integer dtype become the dtype's min/max, like Gymnasium.
        """
        is_low = which == "low"
        infinite = -np.inf if is_low else np.inf
        if _is_float_integer(bound):
            if np.isnan(bound):
                raise ValueError(f"No {which} value can be equal to `np.nan`, {which}={bound}")
            bounded = np.full(self._shape, (bound > infinite) if is_low else (bound < infinite))
            if bound == infinite:
                if self.dtype.kind == "i":
                    bound = dtype_limit
                elif self.dtype.kind in ("u", "b"):
                    raise ValueError(
                        f"Box unsigned int and bool dtypes don't support `{infinite}`, {which}={bound}"
                    )
            elif (bound < dtype_limit) if is_low else (bound > dtype_limit):
                raise ValueError(
                    f"Box {which} is out of bounds of the dtype range, {which}={bound}, "
                    f"dtype limit={dtype_limit}"
                )
            return np.full(self._shape, bound, dtype=self.dtype), bounded

        if not isinstance(bound, np.ndarray):
            raise ValueError(
                f"Box {which} must be a np.ndarray, integer, or float, actual type={type(bound)}"
            )
        if bound.dtype.kind not in ("f", "i", "u", "b"):
            raise ValueError(
                f"Box {which} must be a floating, integer, or bool dtype, actual dtype={bound.dtype}"
            )
        if np.any(np.isnan(bound)):
            raise ValueError(f"No {which} value can be equal to `np.nan`, {which}={bound}")
        bounded = (bound > infinite) if is_low else (bound < infinite)
        at_inf = bound == infinite
        if np.any(at_inf):
            if self.dtype.kind == "i":
                bound = bound.copy()  # unlike Gymnasium, never modify the caller's array
                bound[at_inf] = dtype_limit
            elif self.dtype.kind in ("u", "b"):
                raise ValueError(
                    f"Box unsigned int and bool dtypes don't support `{infinite}`, {which}={bound}"
                )
        elif bound.dtype != self.dtype and np.any(
            (bound < dtype_limit) if is_low else (bound > dtype_limit)
        ):
            raise ValueError(
                f"Box {which} is out of bounds of the dtype range, {which}={bound}, "
                f"dtype limit={dtype_limit}"
            )
        return bound.astype(self.dtype), np.asarray(bounded)

    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of the elements (never ``None`` for a Box)."""
        return self._shape

    def is_bounded(self, manner: str = "both") -> bool:
        """Whether every dimension is bounded ``"below"``, ``"above"`` or on ``"both"`` sides."""
        below = bool(np.all(self.bounded_below))
        above = bool(np.all(self.bounded_above))
        if manner == "both":
            return below and above
        if manner == "below":
            return below
        if manner == "above":
            return above
        raise ValueError(f"manner is not in {{'below', 'above', 'both'}}, actual value: {manner}")

    def sample(self, mask: None = None) -> np.ndarray:
        """Draw an element: uniform on bounded dims, (shifted) exponential on half-bounded
        dims, standard normal on unbounded dims; integer dtypes are floored (``high`` included).
        """
        if mask is not None:
            raise ValueError(f"Box.sample cannot be provided a mask, actual value: {mask}")
        high = self.high if self.dtype.kind == "f" else self.high.astype("int64") + 1
        sample = np.empty(self._shape)

        unbounded = ~self.bounded_below & ~self.bounded_above
        upp_bounded = ~self.bounded_below & self.bounded_above
        low_bounded = self.bounded_below & ~self.bounded_above
        bounded = self.bounded_below & self.bounded_above

        rng = self.np_random
        sample[unbounded] = rng.normal(size=unbounded[unbounded].shape)
        sample[low_bounded] = (
            rng.exponential(size=low_bounded[low_bounded].shape) + self.low[low_bounded]
        )
        sample[upp_bounded] = -rng.exponential(size=upp_bounded[upp_bounded].shape) + high[upp_bounded]
        sample[bounded] = rng.uniform(
            low=self.low[bounded], high=high[bounded], size=bounded[bounded].shape
        )

        if self.dtype.kind in ("i", "u", "b"):
            sample = np.floor(sample)
        if self.dtype.kind in ("i", "u"):
            iinfo = np.iinfo(self.dtype)
            dtype_min, dtype_max = int(iinfo.min), int(iinfo.max)
            if self.dtype.kind == "i":
                dtype_min += 2
                dtype_max -= 2
            sample = sample.clip(min=dtype_min, max=dtype_max)
        sample = sample.astype(self.dtype)
        if self.dtype == np.int64:
            sample = sample.clip(min=self.low, max=self.high)
        return sample

    def contains(self, x: Any) -> bool:
        """True if ``x`` (an ndarray, or anything ``np.asarray`` accepts, e.g. a list) has
        this shape, a dtype that casts safely to ``self.dtype``, and lies within the bounds.
        """
        if not isinstance(x, np.ndarray):
            try:
                x = np.asarray(x, dtype=self.dtype)
            except (ValueError, TypeError):
                return False
        return bool(
            np.can_cast(x.dtype, self.dtype)
            and x.shape == self._shape
            and np.all(x >= self.low)
            and np.all(x <= self.high)
        )

    def __repr__(self) -> str:
        return f"Box({self.low_repr}, {self.high_repr}, {self._shape}, {self.dtype})"

    def __eq__(self, other: Any) -> bool:
        return (
            isinstance(other, NumpyBox)
            and self._shape == other._shape
            and self.dtype == other.dtype
            and bool(np.allclose(self.low, other.low))
            and bool(np.allclose(self.high, other.high))
        )


class Discrete(Space):
    """The integers ``{start, start + 1, ..., start + n - 1}`` (elements are ``np.int64``).

    Args:
        n: number of elements (positive integer).
        seed: see :class:`Space`.
        start: smallest element.
    """

    def __init__(self, n, seed=None, start=0):
        assert np.issubdtype(type(n), np.integer), (
            f"Expects `n` to be an integer, actual dtype: {type(n)}"
        )
        assert n > 0, "n (counts) have to be positive"
        assert np.issubdtype(type(start), np.integer), (
            f"Expects `start` to be an integer, actual type: {type(start)}"
        )
        self.n = np.int64(n)
        self.start = np.int64(start)
        super().__init__((), np.int64, seed)

    def sample(self, mask: np.ndarray | None = None) -> np.int64:
        """Draw an element uniformly; ``mask`` (int8 array of shape ``(n,)``, 1 = allowed)
        restricts the choice, an all-zero mask gives ``start``.
        """
        if mask is not None:
            assert isinstance(mask, np.ndarray), f"The expected type of the mask is np.ndarray, actual type: {type(mask)}"
            assert mask.dtype == np.int8, f"The expected dtype of the mask is np.int8, actual dtype: {mask.dtype}"
            assert mask.shape == (self.n,), f"The expected shape of the mask is {(self.n,)}, actual shape: {mask.shape}"
            valid = mask == 1
            assert np.all(np.logical_or(mask == 0, valid)), f"All values of a mask should be 0 or 1, actual values: {mask}"
            if np.any(valid):
                return self.start + self.np_random.choice(np.where(valid)[0])
            return self.start
        return self.start + self.np_random.integers(self.n)

    def contains(self, x: Any) -> bool:
        """True for a python int or a 0-d numpy integer in ``[start, start + n)``."""
        if isinstance(x, int):
            as_int64 = np.int64(x)
        elif isinstance(x, (np.generic, np.ndarray)) and (
            np.issubdtype(x.dtype, np.integer) and x.shape == ()
        ):
            as_int64 = np.int64(x)
        else:
            return False
        return bool(self.start <= as_int64 < self.start + self.n)

    def __repr__(self) -> str:
        if self.start != 0:
            return f"Discrete({self.n}, start={self.start})"
        return f"Discrete({self.n})"

    def __eq__(self, other: Any) -> bool:
        return isinstance(other, NumpyDiscrete) and self.n == other.n and self.start == other.start


class Dict(Space, collections.abc.Mapping):
    """A dictionary of named subspaces; elements are dicts of elements of the subspaces.

    Key order: as Gymnasium, a plain mapping is sorted by key when the keys are
    comparable (insertion order otherwise); an ``OrderedDict`` or a sequence of
    ``(key, space)`` pairs keeps its order; keyword subspaces are appended.

    Args:
        spaces: mapping or sequence of ``(key, space)`` pairs, or ``None``.
        seed: ``None``, an int (seeds a generator that seeds every subspace), a dict of
            per-key seeds, or a :class:`numpy.random.Generator` for this space.
        **spaces_kwargs: further subspaces by keyword.
    """

    def __init__(self, spaces=None, seed=None, **spaces_kwargs):
        if isinstance(spaces, collections.OrderedDict):
            spaces_dict = dict(spaces.items())
        elif isinstance(spaces, collections.abc.Mapping):
            try:
                spaces_dict = dict(sorted(spaces.items()))
            except TypeError:
                spaces_dict = dict(spaces.items())
        elif isinstance(spaces, collections.abc.Sequence):
            spaces_dict = dict(spaces)
        elif spaces is None:
            spaces_dict = {}
        else:
            raise TypeError(
                "Unexpected Dict space input, expecting dict, OrderedDict or Sequence, "
                f"actual type: {type(spaces)}"
            )
        for key, space in spaces_kwargs.items():
            if key in spaces_dict:
                raise ValueError(f"Dict space keyword '{key}' already exists in the spaces dictionary.")
            spaces_dict[key] = space
        for key, space in spaces_dict.items():
            assert isinstance(space, NumpySpace), (
                f"Dict space element is not an instance of Space: key='{key}', space={space}"
            )
        self.spaces: dict[Any, Space] = spaces_dict
        super().__init__(None, None, seed)

    def seed(self, seed: int | dict | None = None) -> dict:
        """Seed every subspace; returns a dict of the seeds the subspaces used."""
        if seed is None:
            return {key: space.seed(None) for key, space in self.spaces.items()}
        if isinstance(seed, (int, np.integer)) and not isinstance(seed, bool):
            super().seed(int(seed))
            subseeds = self.np_random.integers(np.iinfo(np.int32).max, size=len(self.spaces))
            return {
                key: space.seed(int(subseed))
                for (key, space), subseed in zip(self.spaces.items(), subseeds)
            }
        if isinstance(seed, dict):
            if seed.keys() != self.spaces.keys():
                raise ValueError(
                    f"The seed keys: {seed.keys()} are not identical to space keys: {self.spaces.keys()}"
                )
            return {key: self.spaces[key].seed(seed[key]) for key in seed}
        raise TypeError(f"Expected seed type: dict, int or None, actual type: {type(seed)}")

    def sample(self, mask: dict | None = None) -> dict:
        """A dict with an independent sample of every subspace (``mask``: per-key masks)."""
        if mask is not None:
            assert isinstance(mask, dict), f"Expected sample mask to be a dict, actual type: {type(mask)}"
            assert mask.keys() == self.spaces.keys(), (
                f"Expected sample mask keys to be same as space keys, mask keys: {mask.keys()}, "
                f"space keys: {self.spaces.keys()}"
            )
            return {k: space.sample(mask=mask[k]) for k, space in self.spaces.items()}
        return {k: space.sample() for k, space in self.spaces.items()}

    def contains(self, x: Any) -> bool:
        """True for a dict with exactly these keys whose values lie in the subspaces."""
        if isinstance(x, dict) and x.keys() == self.spaces.keys():
            return all(x[key] in self.spaces[key] for key in self.spaces)
        return False

    def __getitem__(self, key) -> Space:
        return self.spaces[key]

    def __setitem__(self, key, value: Space) -> None:
        assert isinstance(value, NumpySpace), (
            f"Trying to set {key} to Dict space with value that is not a space, actual type: {type(value)}"
        )
        self.spaces[key] = value

    def keys(self) -> collections.abc.KeysView:
        """The subspace keys, in order."""
        return collections.abc.KeysView(self.spaces)

    def __iter__(self) -> Iterator:
        yield from self.spaces

    def __len__(self) -> int:
        return len(self.spaces)

    def __repr__(self) -> str:
        return "Dict(" + ", ".join(f"{k!r}: {s}" for k, s in self.spaces.items()) + ")"

    def __eq__(self, other: Any) -> bool:
        return isinstance(other, NumpyDict) and self.spaces == other.spaces

    __hash__ = None  # mutable, compared by value (Mapping would otherwise not define it)


def batch_space(space: Space, n: int = 1) -> Space:
    """The space of ``n`` stacked elements of ``space`` (as ``gymnasium.vector.utils.batch_space``).

    * ``Box`` -> ``Box`` of shape ``(n, *space.shape)`` with the bounds repeated.
    * ``Dict`` -> ``Dict`` of the batched subspaces.
    * ``Discrete`` -> integer ``Box`` of shape ``(n,)`` over ``[start, start + n - 1]``
      (Gymnasium returns a ``MultiDiscrete`` with the same elements; this numpy-only
      module has no ``MultiDiscrete``).

    The batched space's generator is a copy of ``space.np_random``.
    """
    assert isinstance(n, (int, np.integer)) and not isinstance(n, bool) and n > 0, (
        f"Expects the batch size to be a positive integer, actual value: {n!r}"
    )
    n = int(n)
    if isinstance(space, NumpyBox):
        reps = (n,) + (1,) * space.low.ndim
        return NumpyBox(
            low=np.tile(space.low, reps),
            high=np.tile(space.high, reps),
            dtype=space.dtype,
            seed=deepcopy(space.np_random),
        )
    if isinstance(space, NumpyDiscrete):
        return NumpyBox(
            low=np.full((n,), space.start, dtype=space.dtype),
            high=np.full((n,), space.start + space.n - 1, dtype=space.dtype),
            dtype=space.dtype,
            seed=deepcopy(space.np_random),
        )
    if isinstance(space, NumpyDict):
        return NumpyDict(
            collections.OrderedDict((k, batch_space(s, n)) for k, s in space.spaces.items()),
            seed=deepcopy(space.np_random),
        )
    raise TypeError(f"batch_space does not support spaces of type {type(space)}: {space!r}")


# The numpy-only implementation stays reachable under these names.
NumpySpace, NumpyBox, NumpyDiscrete, NumpyDict = Space, Box, Discrete, Dict
numpy_batch_space = batch_space

try:  # prefer the real thing, so slung envs interoperate with gymnasium
    import gymnasium.spaces as _gym_spaces
    from gymnasium.vector.utils import batch_space as _gym_batch_space
except ImportError:
    HAVE_GYMNASIUM = False
else:
    HAVE_GYMNASIUM = True
    Space = _gym_spaces.Space  # noqa: F811
    Box = _gym_spaces.Box  # noqa: F811
    Discrete = _gym_spaces.Discrete  # noqa: F811
    Dict = _gym_spaces.Dict  # noqa: F811
    batch_space = _gym_batch_space  # noqa: F811
