"""Tests of slung.envs.spaces (numpy-only spaces, or gymnasium's when it is installed).

The modules are imported from the built package (PYTHONPATH=build/python, as ctest sets it).
"""

import collections
import importlib
import importlib.util
import pathlib
import sys

import numpy as np
import pytest

def load_envs_module(name):
    """slung.envs.<name> from the built package (PYTHONPATH=build/python)."""
    return importlib.import_module(f"slung.envs.{name}")


spaces = load_envs_module("spaces")
Box, Discrete, Dict, batch_space = spaces.Box, spaces.Discrete, spaces.Dict, spaces.batch_space


# ----------------------------------------------------------------------------- Box


def test_box_scalar_bounds_broadcast_to_shape():
    box = Box(-1.0, 2.0, shape=(3, 4))
    assert box.shape == (3, 4) and box.dtype == np.float32
    assert box.low.shape == (3, 4) and box.low.dtype == np.float32
    assert np.all(box.low == -1.0) and np.all(box.high == 2.0)
    assert repr(box) == "Box(-1.0, 2.0, (3, 4), float32)"


def test_box_shape_from_array_bounds_and_scalar_default():
    box = Box(np.array([-1.0, -2.0]), np.array([2.0, 4.0]), dtype=np.float64)
    assert box.shape == (2,) and box.dtype == np.float64
    assert repr(box) == "Box([-1. -2.], [2. 4.], (2,), float64)"
    assert Box(np.zeros(3), 1.0).shape == (3,)
    assert Box(0, 1).shape == (1,)


@pytest.mark.parametrize(
    "kwargs, error",
    [
        (dict(low=np.zeros(2), high=np.ones(3)), ValueError),  # mismatched shapes
        (dict(low=np.zeros(2), high=np.ones(2), shape=(3,)), ValueError),
        (dict(low=1.0, high=0.0, shape=(2,)), ValueError),  # low > high
        (dict(low=np.nan, high=1.0, shape=(2,)), ValueError),
        (dict(low=0.0, high=1.0, shape=(2,), dtype=None), ValueError),
        (dict(low=0.0, high=1.0, shape=(2,), dtype=np.str_), ValueError),
        (dict(low=-np.inf, high=1, shape=(2,), dtype=np.uint8), ValueError),
        (dict(low=0, high=300, shape=(2,), dtype=np.uint8), ValueError),  # outside dtype
        (dict(low=[0, 0], high=[1, 1]), ValueError),  # lists are not bounds (as gymnasium)
        (dict(low=0.0, high=1.0, shape=2), TypeError),
    ],
)
def test_box_rejects_bad_arguments(kwargs, error):
    with pytest.raises(error):
        Box(**kwargs)


def test_box_does_not_modify_caller_bounds():
    low = np.array([-np.inf, 0.0])
    box = Box(low, np.array([5.0, 5.0]), dtype=np.int32)
    assert np.isneginf(low[0])
    assert box.low[0] == np.iinfo(np.int32).min and not box.bounded_below[0]


def test_box_is_bounded():
    box = Box(np.array([-1.0, -np.inf, 0.0]), np.array([1.0, 0.0, np.inf]))
    assert not box.is_bounded()
    assert not box.is_bounded("below") and not box.is_bounded("above")
    assert Box(0.0, np.inf, shape=(2,)).is_bounded("below")
    assert Box(-1.0, 1.0, shape=(2,)).is_bounded("both")
    with pytest.raises(ValueError):
        box.is_bounded("sideways")


@pytest.mark.parametrize("dtype", [np.float32, np.float64, np.int64, np.int32, np.uint8])
def test_box_sample_within_bounds(dtype):
    first = 1 if np.dtype(dtype).kind == "u" else -3
    box = Box(np.array([first, 0, 2]), np.array([first + 2, 4, 2]), dtype=dtype, seed=0)
    samples = np.array([box.sample() for _ in range(500)])
    assert samples.dtype == np.dtype(dtype)
    assert all(s in box for s in samples)
    assert np.all(samples >= box.low) and np.all(samples <= box.high)
    assert np.all(samples[:, 2] == 2)
    if np.dtype(dtype).kind in "iu":  # integer boxes include high
        assert set(samples[:, 0].tolist()) == {first, first + 1, first + 2}


def test_box_sample_unbounded_and_half_bounded():
    box = Box(np.array([-np.inf, 1.0, -np.inf]), np.array([np.inf, np.inf, -2.0]), seed=3)
    samples = np.array([box.sample() for _ in range(1000)])
    assert np.all(np.isfinite(samples))
    assert np.all(samples[:, 1] >= 1.0) and np.all(samples[:, 2] <= -2.0)
    assert samples[:, 0].min() < 0 < samples[:, 0].max()  # normal, both signs
    assert abs(samples[:, 1].mean() - 2.0) < 0.2  # 1 + Exp(1)


def test_box_bool_sample():
    box = Box(0, 1, shape=(50,), dtype=np.bool_, seed=1)
    sample = box.sample()
    assert sample.dtype == np.bool_ and sample in box and 0 < sample.sum() < 50


def test_box_contains():
    box = Box(-1.0, 1.0, shape=(2,))
    assert box.contains(np.array([0.0, 1.0], dtype=np.float32))
    assert np.array([-1.0, 1.0], dtype=np.float32) in box
    assert [0.5, -0.5] in box  # lists are cast
    assert np.array([0, 1], dtype=np.int8) in box  # int8 casts safely to float32
    assert np.array([0.0, 0.0, 0.0], dtype=np.float32) not in box  # shape
    assert np.zeros((1, 2), dtype=np.float32) not in box
    assert np.array([0.0, 0.0]) not in box  # float64 does not cast safely to float32
    assert np.array([0.0, 1.5], dtype=np.float32) not in box  # out of bounds
    assert np.array([np.nan, 0.0], dtype=np.float32) not in box
    assert "ab" not in box and None not in box


def test_box_seed_determinism():
    box = Box(-1.0, 1.0, shape=(4,))
    assert box.seed(7) == [7]
    first = [box.sample() for _ in range(3)]
    box.seed(7)
    assert all(np.array_equal(a, box.sample()) for a in first)
    other = Box(-1.0, 1.0, shape=(4,), seed=7)
    assert np.array_equal(other.sample(), first[0])
    assert not np.array_equal(Box(-1.0, 1.0, shape=(4,), seed=8).sample(), first[0])
    assert isinstance(box.np_random, np.random.Generator)
    with pytest.raises(Exception):
        box.seed(-1)


def test_box_seed_none_returns_fresh_seed():
    box = Box(0.0, 1.0, shape=(2,))
    (seed,) = box.seed(None)
    sample = box.sample()
    box.seed(seed)
    assert np.array_equal(box.sample(), sample)


def test_box_equality():
    assert Box(-1.0, 1.0, shape=(2,)) == Box(np.array([-1.0, -1.0]), np.array([1.0, 1.0]), dtype=np.float32)
    assert Box(-1.0, 1.0, shape=(2,)) != Box(-1.0, 1.0, shape=(3,))
    assert Box(-1.0, 1.0, shape=(2,)) != Box(-1.0, 1.0, shape=(2,), dtype=np.float64)
    assert Box(-1.0, 1.0, shape=(2,)) != Box(-1.0, 2.0, shape=(2,))
    assert Box(0, 1, shape=(2,)) != Discrete(2)


# ----------------------------------------------------------------------------- Discrete


def test_discrete_sample_contains_and_repr():
    space = Discrete(5, start=-2, seed=0)
    samples = {int(space.sample()) for _ in range(300)}
    assert samples == {-2, -1, 0, 1, 2}
    assert isinstance(space.sample(), np.int64)
    assert space.shape == () and space.dtype == np.int64
    assert 2 in space and np.int64(-2) in space and np.array(0) in space
    assert 3 not in space and -3 not in space
    assert 1.0 not in space and np.array([0]) not in space and "1" not in space
    assert repr(space) == "Discrete(5, start=-2)" and repr(Discrete(3)) == "Discrete(3)"
    assert Discrete(3) == Discrete(3) and Discrete(3) != Discrete(3, start=1)


def test_discrete_seed_and_mask():
    space = Discrete(10)
    space.seed(5)
    first = [space.sample() for _ in range(10)]
    space.seed(5)
    assert first == [space.sample() for _ in range(10)]
    mask = np.zeros(10, dtype=np.int8)
    mask[[3, 7]] = 1
    assert {int(space.sample(mask=mask)) for _ in range(50)} == {3, 7}
    assert space.sample(mask=np.zeros(10, dtype=np.int8)) == 0


def test_discrete_rejects_bad_n():
    with pytest.raises(AssertionError):
        Discrete(0)
    with pytest.raises(AssertionError):
        Discrete(2.5)


# ----------------------------------------------------------------------------- Dict


def test_dict_keys_sample_contains():
    space = Dict({"position": Box(-1, 1, shape=(2,)), "color": Discrete(3)}, seed=42)
    assert list(space.keys()) == ["color", "position"]  # sorted, as gymnasium
    assert isinstance(space["color"], Discrete) and len(space) == 2
    sample = space.sample()
    assert isinstance(sample, dict) and list(sample) == ["color", "position"]
    assert sample in space
    # the same values as gymnasium's documented example (same seeding scheme)
    assert sample["color"] == 0
    np.testing.assert_allclose(sample["position"], [-0.3991573, 0.21649833], rtol=1e-6)
    assert {"color": 1} not in space  # missing key
    assert {"color": 1, "position": np.zeros(2, np.float32), "x": 0} not in space
    assert {"color": 5, "position": np.zeros(2, np.float32)} not in space
    assert [1, np.zeros(2, np.float32)] not in space
    assert repr(space) == "Dict('color': Discrete(3), 'position': Box(-1.0, 1.0, (2,), float32))"


def test_dict_order_kwargs_nesting_and_equality():
    ordered = Dict(collections.OrderedDict([("z", Discrete(2)), ("a", Discrete(3))]))
    assert list(ordered.keys()) == ["z", "a"]
    nested = Dict(inner=Dict(speed=Box(0.0, 1.0, shape=())), flag=Discrete(2))
    assert nested.sample() in nested
    assert Dict(a=Discrete(2)) == Dict({"a": Discrete(2)}) != Dict({"a": Discrete(3)})
    with pytest.raises(ValueError):
        Dict({"a": Discrete(2)}, a=Discrete(2))


def test_dict_seed_determinism():
    def make():
        return Dict({"b": Box(-1.0, 1.0, shape=(3,)), "d": Discrete(100)})

    one, two = make(), make()
    one.seed(11)
    two.seed(11)
    for _ in range(3):
        s1, s2 = one.sample(), two.sample()
        assert np.array_equal(s1["b"], s2["b"]) and s1["d"] == s2["d"]
    assert Dict({"b": Box(-1.0, 1.0, shape=(3,))}, seed=11).sample()["b"] in one["b"]


# ----------------------------------------------------------------------------- batch_space


def test_batch_space_box():
    single = Box(np.array([-1.0, 0.0]), np.array([1.0, 5.0]), seed=4)
    batched = batch_space(single, 3)
    assert isinstance(batched, Box)
    assert batched.shape == (3, 2) and batched.dtype == np.float32
    assert np.array_equal(batched.low, np.tile(single.low, (3, 1)))
    assert np.array_equal(batched.high, np.tile(single.high, (3, 1)))
    sample = batched.sample()
    assert sample in batched and all(row in single for row in sample)
    assert batch_space(Box(0.0, 1.0, shape=(2, 2)), 5).shape == (5, 2, 2)
    with pytest.raises(AssertionError):
        batch_space(single, 0)


def test_batch_space_is_deterministic_after_seed():
    single = Box(-1.0, 1.0, shape=(2,))
    single.seed(9)
    first = batch_space(single, 4).sample()
    single.seed(9)
    assert np.array_equal(batch_space(single, 4).sample(), first)


def test_batch_space_dict_and_discrete():
    single = Dict({"obs": Box(-1.0, 1.0, shape=(2,)), "mode": Discrete(3, start=1)})
    batched = batch_space(single, 4)
    assert isinstance(batched, Dict) and list(batched.keys()) == list(single.keys())
    assert batched["obs"].shape == (4, 2)
    sample = batched.sample()
    assert sample in batched
    assert np.array([1, 3, 2, 1]) in batched["mode"]
    assert np.array([0, 1, 1, 1]) not in batched["mode"]
