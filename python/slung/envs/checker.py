"""API conformance checkers for the slung environments.

Three checkers, one per API the slung environments implement:

* :func:`check_env` - a single Gymnasium ``Env`` (the checks of Gymnasium 1.x's
  ``gymnasium.utils.env_checker.check_env`` and its passive checker, own code);
* :func:`check_parallel_env` - a PettingZoo ``ParallelEnv`` (the checks of PettingZoo's
  ``parallel_api_test``, plus seeding determinism);
* :func:`check_vector_env` - a Gymnasium ``VectorEnv``.

Each raises :class:`AssertionError` with a message naming the call and the value at
fault, and returns ``None`` when the environment conforms.  Soft problems that
Gymnasium only warns about (no declared ``render_modes``, a seed default other than
``None``, degenerate Box bounds) are reported with :func:`warnings.warn`.

Beyond types, shapes and dtypes, every checker verifies:

* no NaN or infinity in observations and rewards;
* determinism: two rollouts started with ``reset(seed=seed)`` and fed the same actions
  (drawn from the action space(s) seeded with ``seed``) return equal observations,
  rewards, flags and step infos;
* no aliasing: no two observations returned by the environment (by successive calls,
  or for different agents) share memory, no returned observation is later modified by
  the environment, and overwriting the returned observations in place does not change
  what the environment returns next (the environment must not keep a reference to them).

The checkers call ``reset`` and ``step`` but never ``close``: they check that ``close``
is callable and leave the environment usable (Gymnasium's checker does the same).
They work with the numpy-only spaces of :mod:`slung.envs.spaces` and, if installed,
with Gymnasium's spaces.  Requires numpy only.
"""

from __future__ import annotations

import copy
import inspect
import math
import warnings
from typing import Any, Iterator

import numpy as np

from .spaces import Box, Dict, Discrete, Space, batch_space

__all__ = ["check_env", "check_parallel_env", "check_vector_env", "data_equivalence"]


# --------------------------------------------------------------------------- helpers


def _require(condition: Any, message: str) -> None:
    """Raise ``AssertionError(message)`` unless ``condition`` (works under ``python -O``)."""
    if not condition:
        raise AssertionError(message)


def _describe(value: Any) -> str:
    """Short description of a returned value for error messages."""
    if isinstance(value, tuple):
        return f"a {len(value)}-tuple"
    return f"a {type(value).__name__}"


def data_equivalence(data_1: Any, data_2: Any, exact: bool = False) -> bool:
    """Whether two returned values (observations, rewards, flags, infos) are equivalent.

    Same type required; dicts, lists and tuples compare element-wise; arrays need the
    same shape and dtype; floating values compare with ``rtol = atol = 1e-5`` unless
    ``exact``; NaN equals NaN.
    """
    if type(data_1) is not type(data_2):
        return False
    if isinstance(data_1, dict):
        return data_1.keys() == data_2.keys() and all(
            data_equivalence(data_1[k], data_2[k], exact) for k in data_1
        )
    if isinstance(data_1, (tuple, list)):
        return len(data_1) == len(data_2) and all(
            data_equivalence(a, b, exact) for a, b in zip(data_1, data_2)
        )
    if isinstance(data_1, np.ndarray):
        if data_1.shape != data_2.shape or data_1.dtype != data_2.dtype:
            return False
        if data_1.dtype == object:
            return all(data_equivalence(a, b, exact) for a, b in zip(data_1.flat, data_2.flat))
        if data_1.dtype.kind in "fc":
            if exact:
                return bool(np.array_equal(data_1, data_2, equal_nan=True))
            return bool(np.allclose(data_1, data_2, rtol=1e-5, atol=1e-5, equal_nan=True))
        return bool(np.array_equal(data_1, data_2))
    if isinstance(data_1, (float, np.floating)):
        if math.isnan(data_1) or math.isnan(data_2):
            return math.isnan(data_1) and math.isnan(data_2)
        if exact:
            return bool(data_1 == data_2)
        return math.isclose(data_1, data_2, rel_tol=1e-5, abs_tol=1e-5)
    try:
        return bool(data_1 == data_2)
    except Exception:  # noqa: BLE001 - incomparable values are not equivalent
        return False


def _leaves(value: Any, path: str) -> Iterator[tuple[str, Any]]:
    """Yield ``(path, leaf)`` for every non-container value inside dicts/lists/tuples."""
    if isinstance(value, dict):
        for key, sub in value.items():
            yield from _leaves(sub, f"{path}[{key!r}]")
    elif isinstance(value, (list, tuple)):
        for i, sub in enumerate(value):
            yield from _leaves(sub, f"{path}[{i}]")
    else:
        yield path, value


def _check_finite(value: Any, where: str, name: str) -> None:
    """No NaN or infinity anywhere in ``value``."""
    for path, leaf in _leaves(value, name):
        if isinstance(leaf, np.ndarray) and leaf.dtype.kind in "fc":
            _require(
                bool(np.all(np.isfinite(leaf))),
                f"{where}: the {path} contain(s) NaN or infinity: {leaf!r}",
            )
        elif isinstance(leaf, (float, np.floating, complex, np.complexfloating)):
            _require(
                bool(np.isfinite(leaf)), f"{where}: the {path} is NaN or infinite: {leaf!r}"
            )


def _check_space(space: Any, what: str) -> None:
    """``space`` is a Space and, for a Box, its bounds have its shape."""
    _require(
        isinstance(space, Space),
        f"{what} must be an instance of {Space.__module__}.{Space.__qualname__}, "
        f"got {type(space).__name__}: {space!r}",
    )
    if isinstance(space, Box):
        _require(
            space.low.shape == space.shape and space.high.shape == space.shape,
            f"{what}: the Box bounds must have the Box's shape {space.shape}, "
            f"low.shape={space.low.shape}, high.shape={space.high.shape}",
        )
        _require(
            not np.any(space.low > space.high), f"{what}: some Box low bounds exceed high: {space}"
        )
        if np.any(space.low == space.high):
            warnings.warn(f"{what}: some Box dimensions have low == high: {space}", stacklevel=3)
    elif isinstance(space, Dict):
        for key, sub in space.spaces.items():
            _check_space(sub, f"{what}[{key!r}]")


def _check_in_space(value: Any, space: Space, where: str, name: str = "observation") -> None:
    """``value`` is an element of ``space``, finite, with exactly the space's type/dtype.

    Box elements must be ndarrays of the Box's shape and dtype; Discrete elements a
    python int or an ``np.int64``-like numpy integer scalar (not a bool); Dict elements
    dicts with exactly the space's keys.  Other spaces are checked with ``contains``.
    """
    if isinstance(space, Dict):
        _require(
            isinstance(value, dict),
            f"{where}: the {name} must be a dict for a Dict space, got {type(value).__name__}",
        )
        _require(
            set(value.keys()) == set(space.keys()),
            f"{where}: the {name} keys {sorted(map(str, value.keys()))} differ from the Dict "
            f"space keys {sorted(map(str, space.keys()))}",
        )
        for key, sub in space.spaces.items():
            _check_in_space(value[key], sub, where, f"{name}[{key!r}]")
        return
    if isinstance(space, Box):
        _require(
            isinstance(value, np.ndarray),
            f"{where}: the {name} must be a numpy array for a Box space, got "
            f"{type(value).__name__}: {value!r}",
        )
        _require(
            value.shape == space.shape,
            f"{where}: the {name} has shape {value.shape}, its space {space} has shape {space.shape}",
        )
        _require(
            value.dtype == space.dtype,
            f"{where}: the {name} has dtype {value.dtype}, its space {space} has dtype "
            f"{space.dtype} (they must be exactly the same)",
        )
        _check_finite(value, where, name)
        _require(
            space.contains(value),
            f"{where}: the {name} is outside its space {space}: {value!r}",
        )
        return
    if isinstance(space, Discrete):
        _require(
            isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_)),
            f"{where}: the {name} must be a python int or a numpy integer for a Discrete space, "
            f"got {type(value).__name__}: {value!r}",
        )
        if isinstance(value, np.integer):
            _require(
                value.dtype == space.dtype,
                f"{where}: the {name} has dtype {value.dtype}, its space {space} has dtype {space.dtype}",
            )
        _require(space.contains(value), f"{where}: the {name} is outside its space {space}: {value!r}")
        return
    # Any other (gymnasium) space: membership, finiteness and the dtype when it has one.
    _check_finite(value, where, name)
    dtype = getattr(space, "dtype", None)
    if isinstance(value, np.ndarray) and dtype is not None:
        _require(
            value.dtype == dtype,
            f"{where}: the {name} has dtype {value.dtype}, its space {space} has dtype {dtype}",
        )
    _require(space.contains(value), f"{where}: the {name} is outside its space {space}: {value!r}")


def _check_reward(reward: Any, where: str, name: str = "reward") -> None:
    """A python float or numpy floating scalar, finite."""
    _require(
        isinstance(reward, (float, np.floating)),
        f"{where}: the {name} must be a python float or a numpy floating scalar, got "
        f"{type(reward).__name__}: {reward!r}",
    )
    _require(math.isfinite(reward), f"{where}: the {name} is NaN or infinite: {reward!r}")


def _check_flag(flag: Any, where: str, name: str) -> None:
    """A python bool or ``np.bool_``."""
    _require(
        isinstance(flag, (bool, np.bool_)),
        f"{where}: `{name}` must be a bool or np.bool_, got {type(flag).__name__}: {flag!r}",
    )


def _check_common_attributes(env: Any, what: str) -> None:
    """``metadata`` dict, ``render_mode`` attribute consistent with it, callable
    ``reset``/``step``/``close``."""
    metadata = getattr(env, "metadata", None)
    _require(
        isinstance(metadata, dict),
        f"the {what} must have a `metadata` dict attribute, got {type(metadata).__name__}",
    )
    _require(
        hasattr(env, "render_mode"),
        f"the {what} must have a `render_mode` attribute (None when it does not render)",
    )
    render_modes = metadata.get("render_modes")
    if render_modes is None:
        warnings.warn(
            f"the {what} declares no render modes (metadata['render_modes'] is missing or None)",
            stacklevel=3,
        )
    else:
        _require(
            isinstance(render_modes, (list, tuple)) and all(isinstance(m, str) for m in render_modes),
            f"the {what}'s metadata['render_modes'] must be a list of str, got {render_modes!r}",
        )
    if env.render_mode is not None:
        _require(
            render_modes is not None and env.render_mode in render_modes,
            f"the {what}'s render_mode {env.render_mode!r} is not in metadata['render_modes'] "
            f"{render_modes!r}",
        )
    for method in ("reset", "step", "close"):
        _require(callable(getattr(env, method, None)), f"the {what} must have a callable `{method}()`")


def _check_reset_signature(reset: Any, what: str) -> None:
    """``reset`` takes ``seed`` and ``options`` keywords (when its signature is introspectable;
    a compiled method without one is tested by the calls instead)."""
    try:
        signature = inspect.signature(reset)
    except (TypeError, ValueError):
        return
    params = signature.parameters
    has_var_kw = any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params.values())
    for name in ("seed", "options"):
        param = params.get(name)
        _require(
            param is not None or has_var_kw,
            f"{what} must accept a `{name}` keyword argument, its signature is {signature}",
        )
        if param is None:
            continue
        _require(
            param.kind in (inspect.Parameter.POSITIONAL_OR_KEYWORD, inspect.Parameter.KEYWORD_ONLY),
            f"{what}: `{name}` must be usable as a keyword argument, its signature is {signature}",
        )
        if param.default is not None:
            warnings.warn(
                f"{what}: the default of `{name}` should be None, it is "
                f"{'missing' if param.default is inspect.Parameter.empty else repr(param.default)}",
                stacklevel=3,
            )


def _call_reset(env: Any, where: str, **kwargs: Any) -> tuple[Any, Any]:
    """Call ``env.reset(**kwargs)`` and check that it returns a 2-tuple."""
    try:
        result = env.reset(**kwargs)
    except TypeError as err:
        raise AssertionError(
            f"{where} raised TypeError ({err}); reset must accept the keyword arguments "
            "`seed` and `options`"
        ) from err
    _require(
        isinstance(result, tuple) and len(result) == 2,
        f"{where} must return a tuple (obs, info), got {_describe(result)}",
    )
    return result


def _shares_memory(a: np.ndarray, b: np.ndarray) -> bool:
    """``np.shares_memory``, falling back to the bounds test if the exact one is too hard."""
    try:
        return bool(np.shares_memory(a, b))
    except Exception:  # noqa: BLE001 - numpy's TooHardError
        return bool(np.may_share_memory(a, b))


class _AliasTracker:
    """Remembers every observation an environment returned during one rollout.

    :meth:`add` fails if a new observation shares memory with an earlier one, or if an
    earlier one no longer equals the copy taken when it was returned (the environment
    wrote into an array it had handed out).
    """

    def __init__(self) -> None:
        self._seen: list[tuple[str, Any, Any]] = []

    def add(self, label: str, value: Any) -> None:
        """Check ``value`` against everything seen so far, then remember it."""
        new_arrays = [(p, a) for p, a in _leaves(value, label) if isinstance(a, np.ndarray)]
        for old_label, old_value, _ in self._seen:
            for old_path, old_array in _leaves(old_value, old_label):
                if not isinstance(old_array, np.ndarray):
                    continue
                for new_path, new_array in new_arrays:
                    _require(
                        not _shares_memory(old_array, new_array),
                        f"{new_path} shares memory with {old_path}: the environment must "
                        "return a new array each time (e.g. `return self._obs.copy()`), not "
                        "its internal buffer or views of one array",
                    )
        for old_label, old_value, snapshot in self._seen:
            _require(
                data_equivalence(old_value, snapshot, exact=True),
                f"{old_label} was modified in place after it was returned (seen when "
                f"checking {label}): the environment must not keep writing into arrays it "
                "has returned",
            )
        self._seen.append((label, value, copy.deepcopy(value)))

    def refresh_last(self) -> None:
        """Re-take the copy of the last value (after the checker itself overwrote it)."""
        label, value, _ = self._seen[-1]
        self._seen[-1] = (label, value, copy.deepcopy(value))


def _mutate_in_place(value: Any) -> None:
    """Overwrite every writable array inside ``value`` with different values."""
    with np.errstate(all="ignore"):
        for _, leaf in _leaves(value, ""):
            if not (isinstance(leaf, np.ndarray) and leaf.flags.writeable and leaf.size):
                continue
            if leaf.dtype.kind == "b":
                np.logical_not(leaf, out=leaf)
            elif leaf.dtype.kind in "iu":
                np.invert(leaf, out=leaf)
            elif leaf.dtype.kind in "fc":
                leaf[...] = -leaf - 1


def _compare_rollouts(
    first: list[dict],
    second: list[dict],
    problem: str,
    labels: tuple[str, str] = ("first run", "second run"),
) -> None:
    """Fail with ``problem`` and the first differing value if two rollouts differ."""
    for rec_1, rec_2 in zip(first, second):
        for key, value_1 in rec_1.items():
            if key == "where":
                continue
            value_2 = rec_2.get(key)
            _require(
                data_equivalence(value_1, value_2),
                f"{problem}: the {key} returned by {rec_1['where']} differs between two runs\n"
                f"  {labels[0]}: {value_1!r}\n  {labels[1]}: {value_2!r}",
            )
            if not data_equivalence(value_1, value_2, exact=True):
                warnings.warn(
                    f"the {key} returned by {rec_1['where']} is only approximately equal between "
                    "two runs with the same seed and actions",
                    stacklevel=3,
                )
    _require(
        len(first) == len(second),
        f"{problem}: the {labels[0]} made {len(first) - 1} steps before the episode ended, "
        f"the {labels[1]} {len(second) - 1}",
    )


_NONDETERMINISTIC = (
    "non-deterministic environment: reset(seed={seed}) followed by the same actions "
    "(drawn from action spaces seeded with {seed}) must return the same values"
)
_KEEPS_REFERENCE = (
    "the environment keeps a reference to the observations it returns: overwriting them "
    "in place changed what it returned later"
)


_MUTATION_LABELS = ("run leaving the observations alone", "run overwriting them")


# --------------------------------------------------------------------------- Env


def _env_step(env: Any, action: Any, where: str) -> tuple:
    """Call ``env.step(action)`` and check the 5-tuple except the observation."""
    result = env.step(action)
    _require(
        isinstance(result, tuple) and len(result) == 5,
        f"{where} must return a 5-tuple (obs, reward, terminated, truncated, info), got "
        f"{_describe(result)}"
        + (
            " (the old API (obs, reward, done, info) is not supported)"
            if isinstance(result, tuple) and len(result) == 4
            else ""
        ),
    )
    obs, reward, terminated, truncated, info = result
    _check_in_space(obs, env.observation_space, where)
    _check_reward(reward, where)
    _check_flag(terminated, where, "terminated")
    _check_flag(truncated, where, "truncated")
    _require(isinstance(info, dict), f"{where}: the info must be a dict, got {type(info).__name__}")
    return result


def _env_reset(env: Any, where: str, **kwargs: Any) -> tuple[Any, dict]:
    """Call ``env.reset(**kwargs)`` and check ``(obs, info)``."""
    obs, info = _call_reset(env, where, **kwargs)
    _require(isinstance(info, dict), f"{where}: the info must be a dict, got {type(info).__name__}")
    _check_in_space(obs, env.observation_space, where)
    return obs, info


def _env_rollout(env: Any, seed: int, num_steps: int, mutate: bool) -> list[dict]:
    """Seeded reset then up to ``num_steps`` steps; returns copies of what was returned."""
    tracker = _AliasTracker()
    env.action_space.seed(seed)
    where = f"env.reset(seed={seed}, options=None)"
    obs, _ = _env_reset(env, where, seed=seed, options=None)
    records = [{"where": where, "observation": copy.deepcopy(obs)}]
    tracker.add(f"the observation returned by {where}", obs)
    if mutate:
        _mutate_in_place(obs)
        tracker.refresh_last()
    for t in range(1, num_steps + 1):
        action = env.action_space.sample()
        where = f"env.step() #{t} after env.reset(seed={seed})"
        obs, reward, terminated, truncated, info = _env_step(env, action, where)
        records.append(
            {
                "where": where,
                "observation": copy.deepcopy(obs),
                "reward": copy.deepcopy(reward),
                "terminated": terminated,
                "truncated": truncated,
                "info": copy.deepcopy(info),
            }
        )
        tracker.add(f"the observation returned by {where}", obs)
        if mutate:
            _mutate_in_place(obs)
            tracker.refresh_last()
        if terminated or truncated:
            break
    return records


def _check_env_rng(env: Any, seed: int) -> None:
    """If the env keeps a Gymnasium-style ``_np_random`` generator, ``reset(seed)`` must
    set it reproducibly and a different seed must give a different generator."""
    base = getattr(env, "unwrapped", env)
    env.reset(seed=seed)
    rng = getattr(base, "_np_random", None)
    if not isinstance(rng, np.random.Generator):
        return
    state_1 = copy.deepcopy(rng.bit_generator.state)
    env.reset(seed=seed)
    _require(
        base._np_random.bit_generator.state == state_1,
        f"env.reset(seed={seed}) twice left env._np_random in different states: reset must "
        "re-create the generator from the seed",
    )
    env.reset(seed=seed + 333)
    _require(
        base._np_random.bit_generator.state != state_1,
        f"env.reset(seed={seed}) and env.reset(seed={seed + 333}) left env._np_random in the "
        "same state: reset must re-create the generator from the seed",
    )


def check_env(env: Any, *, seed: int = 123, num_steps: int = 5) -> None:
    """Check that ``env`` follows the Gymnasium ``Env`` API.

    Checks: ``action_space``/``observation_space`` are spaces; ``metadata`` is a dict,
    ``render_mode`` exists (and is one of ``metadata["render_modes"]`` unless None),
    ``close`` is callable; ``reset`` accepts ``seed`` and ``options`` keywords and
    returns ``(obs, info)``; ``step`` returns ``(obs, reward, terminated, truncated,
    info)``; every observation is in the observation space with exactly its dtype, finite;
    rewards are finite python/numpy floats; flags are ``bool``/``np.bool_``; infos are
    dicts; determinism and no aliasing (see the module docstring) over ``num_steps``
    steps after ``reset(seed=seed)``; an unseeded ``reset()`` after a seeded one works.

    Raises:
        AssertionError: on the first violation, with a message saying what is wrong.
    """
    _check_common_attributes(env, "environment")
    for name in ("action_space", "observation_space"):
        _require(
            hasattr(env, name),
            f"the environment must have an `{name}` attribute (a space), e.g. set in __init__",
        )
        _check_space(getattr(env, name), f"env.{name}")
    _check_reset_signature(env.reset, "env.reset")

    first = _env_rollout(env, seed, num_steps, mutate=False)
    second = _env_rollout(env, seed, num_steps, mutate=False)
    _compare_rollouts(first, second, _NONDETERMINISTIC.format(seed=seed))
    _check_env_rng(env, seed)

    # An unseeded reset after a seeded one, with and without options, then a step.
    tracker = _AliasTracker()
    obs, _ = _env_reset(env, "env.reset()")
    tracker.add("the observation returned by env.reset()", obs)
    obs, _ = _env_reset(env, "env.reset(options={})", options={})
    tracker.add("the observation returned by env.reset(options={})", obs)
    obs = _env_step(env, env.action_space.sample(), "env.step() after env.reset(options={})")[0]
    tracker.add("the observation returned by env.step() after env.reset(options={})", obs)

    mutated = _env_rollout(env, seed, num_steps, mutate=True)
    _compare_rollouts(first, mutated, _KEEPS_REFERENCE, _MUTATION_LABELS)


# --------------------------------------------------------------------------- ParallelEnv


def _parallel_reset(env: Any, where: str, **kwargs: Any) -> tuple[dict, dict]:
    """Call ``env.reset(**kwargs)`` on a ParallelEnv and check ``(obs_dict, info_dict)``."""
    obs, infos = _call_reset(env, where, **kwargs)
    agents = getattr(env, "agents", None)
    _require(
        isinstance(agents, (list, tuple)),
        f"after {where}, env.agents must be a list of agents, got {type(agents).__name__}",
    )
    _require(
        set(agents) <= set(env.possible_agents),
        f"after {where}, env.agents {list(agents)} contains agents not in env.possible_agents "
        f"{list(env.possible_agents)}",
    )
    for name, value in (("observations", obs), ("infos", infos)):
        _require(
            isinstance(value, dict),
            f"{where}: the {name} must be a dict keyed by agent, got {type(value).__name__}",
        )
        _require(
            set(value) == set(agents),
            f"{where}: the {name} must be keyed by every agent in env.agents {list(agents)}, "
            f"got keys {list(value)}",
        )
    for agent in agents:
        _check_in_space(obs[agent], env.observation_space(agent), where, f"observation of {agent!r}")
        _require(
            isinstance(infos[agent], dict),
            f"{where}: the info of {agent!r} must be a dict, got {type(infos[agent]).__name__}",
        )
    return obs, infos


def _parallel_step(env: Any, actions: dict, where: str, finished: set) -> tuple:
    """Call ``env.step(actions)`` on a ParallelEnv and check the five dicts."""
    live = list(actions)
    result = env.step(actions)
    _require(
        isinstance(result, tuple) and len(result) == 5,
        f"{where} must return a 5-tuple (observations, rewards, terminations, truncations, "
        f"infos), got {_describe(result)}",
    )
    names = ("observations", "rewards", "terminations", "truncations", "infos")
    for name, value in zip(names, result):
        _require(
            isinstance(value, dict),
            f"{where}: the {name} must be a dict keyed by agent, got {type(value).__name__}",
        )
        _require(
            set(value) == set(live),
            f"{where}: the {name} must be keyed by the agents live at the start of the step "
            f"{live}, got keys {list(value)}",
        )
    obs, rewards, terminations, truncations, infos = result
    for agent in live:
        _check_in_space(obs[agent], env.observation_space(agent), where, f"observation of {agent!r}")
        _check_reward(rewards[agent], where, f"reward of {agent!r}")
        _check_flag(terminations[agent], where, f"terminations[{agent!r}]")
        _check_flag(truncations[agent], where, f"truncations[{agent!r}]")
        _require(
            isinstance(infos[agent], dict),
            f"{where}: the info of {agent!r} must be a dict, got {type(infos[agent]).__name__}",
        )
    done = {a for a in live if terminations[a] or truncations[a]}
    agents = list(env.agents)
    _require(
        set(agents) <= set(env.possible_agents),
        f"after {where}, env.agents {agents} contains agents not in env.possible_agents",
    )
    stale = set(agents) & (finished | done)
    _require(
        not stale,
        f"after {where}, env.agents still lists agents that terminated or truncated: "
        f"{sorted(map(str, stale))} (they must be removed and never come back)",
    )
    finished |= done
    return result


def _parallel_rollout(env: Any, seed: int, num_steps: int, mutate: bool) -> list[dict]:
    """Seeded reset then up to ``num_steps`` steps of a ParallelEnv; returns copies."""
    tracker = _AliasTracker()
    for i, agent in enumerate(env.possible_agents):
        env.action_space(agent).seed(seed + i)
    where = f"env.reset(seed={seed}, options=None)"
    obs, _ = _parallel_reset(env, where, seed=seed, options=None)
    records = [{"where": where, "observations": copy.deepcopy(obs), "agents": list(env.agents)}]
    for agent, value in obs.items():
        tracker.add(f"the observation of {agent!r} returned by {where}", value)
        if mutate:
            _mutate_in_place(value)
            tracker.refresh_last()
    finished: set = set()
    for t in range(1, num_steps + 1):
        live = list(env.agents)
        if not live:
            break
        actions = {agent: env.action_space(agent).sample() for agent in live}
        where = f"env.step() #{t} after env.reset(seed={seed})"
        obs, rewards, terminations, truncations, infos = _parallel_step(env, actions, where, finished)
        records.append(
            {
                "where": where,
                "observations": copy.deepcopy(obs),
                "rewards": copy.deepcopy(rewards),
                "terminations": dict(terminations),
                "truncations": dict(truncations),
                "infos": copy.deepcopy(infos),
                "agents": list(env.agents),
            }
        )
        for agent, value in obs.items():
            tracker.add(f"the observation of {agent!r} returned by {where}", value)
            if mutate:
                _mutate_in_place(value)
                tracker.refresh_last()
    return records


def check_parallel_env(env: Any, *, seed: int = 123, num_steps: int = 5) -> None:
    """Check that ``env`` follows the PettingZoo ``ParallelEnv`` API.

    Checks: ``possible_agents`` is a non-empty list of distinct agents;
    ``observation_space(agent)`` and ``action_space(agent)`` are methods returning
    spaces, the same object on every call; ``metadata``/``render_mode``/``close`` as in
    :func:`check_env`; ``reset(seed=, options=)`` returns ``(observations, infos)``
    keyed by every agent of ``env.agents``; ``step(actions)`` returns ``(observations,
    rewards, terminations, truncations, infos)``, each keyed by the agents live at the
    start of the step; per-agent observations in their spaces with exactly their
    dtype, finite rewards, bool flags, dict infos; finished agents leave ``env.agents``;
    determinism and no aliasing between agents or steps (see the module docstring).

    Raises:
        AssertionError: on the first violation, with a message saying what is wrong.
    """
    _check_common_attributes(env, "parallel environment")
    possible = getattr(env, "possible_agents", None)
    _require(
        isinstance(possible, (list, tuple)) and len(possible) > 0,
        f"the parallel environment must have a non-empty `possible_agents` list, got {possible!r}",
    )
    _require(len(set(possible)) == len(possible), f"env.possible_agents has duplicates: {possible}")
    for method in ("observation_space", "action_space"):
        _require(
            callable(getattr(env, method, None)),
            f"the parallel environment must have a method `{method}(agent)` returning a space",
        )
        for agent in possible:
            space = getattr(env, method)(agent)
            _check_space(space, f"env.{method}({agent!r})")
            _require(
                getattr(env, method)(agent) is space,
                f"env.{method}({agent!r}) must return the same space object on every call "
                "(e.g. decorate it with functools.lru_cache(maxsize=None))",
            )
    _check_reset_signature(env.reset, "env.reset")

    first = _parallel_rollout(env, seed, num_steps, mutate=False)
    second = _parallel_rollout(env, seed, num_steps, mutate=False)
    _compare_rollouts(first, second, _NONDETERMINISTIC.format(seed=seed))

    tracker = _AliasTracker()
    obs, _ = _parallel_reset(env, "env.reset()")
    for agent, value in obs.items():
        tracker.add(f"the observation of {agent!r} returned by env.reset()", value)
    if env.agents:
        actions = {agent: env.action_space(agent).sample() for agent in env.agents}
        where = "env.step() after env.reset()"
        obs = _parallel_step(env, actions, where, set())[0]
        for agent, value in obs.items():
            tracker.add(f"the observation of {agent!r} returned by {where}", value)

    mutated = _parallel_rollout(env, seed, num_steps, mutate=True)
    _compare_rollouts(first, mutated, _KEEPS_REFERENCE, _MUTATION_LABELS)


# --------------------------------------------------------------------------- VectorEnv


def _vector_reset(env: Any, where: str, **kwargs: Any) -> tuple[Any, dict]:
    """Call ``env.reset(**kwargs)`` on a VectorEnv and check ``(obs, infos)``."""
    obs, infos = _call_reset(env, where, **kwargs)
    _require(isinstance(infos, dict), f"{where}: the infos must be a dict, got {type(infos).__name__}")
    _check_vector_obs(env, obs, where)
    return obs, infos


def _check_vector_obs(env: Any, obs: Any, where: str) -> None:
    """Batched observation: shape ``(num_envs, *single_shape)``, exact dtype, in the space."""
    single = env.single_observation_space
    if isinstance(single, Box):
        expected = (env.num_envs,) + tuple(single.shape)
        _require(
            isinstance(obs, np.ndarray) and obs.shape == expected,
            f"{where}: the observations must be an array of shape (num_envs, *single shape) = "
            f"{expected}, got {getattr(obs, 'shape', type(obs).__name__)}",
        )
        _require(
            obs.dtype == single.dtype,
            f"{where}: the observations have dtype {obs.dtype}, the single observation space "
            f"has dtype {single.dtype} (they must be exactly the same)",
        )
    _check_in_space(obs, env.observation_space, where, "observations")


def _vector_step(env: Any, actions: Any, where: str) -> tuple:
    """Call ``env.step(actions)`` on a VectorEnv and check the 5-tuple."""
    result = env.step(actions)
    _require(
        isinstance(result, tuple) and len(result) == 5,
        f"{where} must return a 5-tuple (observations, rewards, terminations, truncations, "
        f"infos), got {_describe(result)}",
    )
    obs, rewards, terminated, truncated, infos = result
    _check_vector_obs(env, obs, where)
    n = env.num_envs
    _require(
        isinstance(rewards, np.ndarray) and rewards.shape == (n,) and rewards.dtype.kind == "f",
        f"{where}: the rewards must be a floating array of shape ({n},), got "
        f"{type(rewards).__name__} {getattr(rewards, 'shape', '')} {getattr(rewards, 'dtype', '')}",
    )
    _check_finite(rewards, where, "rewards")
    for name, flags in (("terminations", terminated), ("truncations", truncated)):
        _require(
            isinstance(flags, np.ndarray) and flags.shape == (n,) and flags.dtype == np.bool_,
            f"{where}: the {name} must be a bool array of shape ({n},), got "
            f"{type(flags).__name__} {getattr(flags, 'shape', '')} {getattr(flags, 'dtype', '')}",
        )
    _require(isinstance(infos, dict), f"{where}: the infos must be a dict, got {type(infos).__name__}")
    return result


def _vector_rollout(env: Any, seed: int, num_steps: int, mutate: bool) -> list[dict]:
    """Seeded reset then ``num_steps`` steps of a VectorEnv (sub-envs autoreset); copies."""
    tracker = _AliasTracker()
    env.action_space.seed(seed)
    where = f"env.reset(seed={seed}, options=None)"
    obs, _ = _vector_reset(env, where, seed=seed, options=None)
    records = [{"where": where, "observations": copy.deepcopy(obs)}]
    tracker.add(f"the observations returned by {where}", obs)
    if mutate:
        _mutate_in_place(obs)
        tracker.refresh_last()
    for t in range(1, num_steps + 1):
        where = f"env.step() #{t} after env.reset(seed={seed})"
        obs, rewards, terminated, truncated, infos = _vector_step(env, env.action_space.sample(), where)
        records.append(
            {
                "where": where,
                "observations": copy.deepcopy(obs),
                "rewards": copy.deepcopy(rewards),
                "terminations": copy.deepcopy(terminated),
                "truncations": copy.deepcopy(truncated),
                "infos": copy.deepcopy(infos),
            }
        )
        tracker.add(f"the observations returned by {where}", obs)
        if mutate:
            _mutate_in_place(obs)
            tracker.refresh_last()
    return records


def check_vector_env(env: Any, *, seed: int = 123, num_steps: int = 5) -> None:
    """Check that ``env`` follows the Gymnasium ``VectorEnv`` API.

    Checks: ``num_envs`` is a positive int; ``single_observation_space`` and
    ``single_action_space`` are spaces and ``observation_space``/``action_space`` equal
    ``batch_space(single_space, num_envs)``; ``metadata``/``render_mode``/``close`` as
    in :func:`check_env`; ``reset(seed=, options=)`` returns ``(observations, infos)``
    with observations of shape ``(num_envs, *single_shape)`` and exactly the single
    space's dtype; ``step(actions)`` returns observations, rewards (floating, shape
    ``(num_envs,)``), terminations and truncations (bool, shape ``(num_envs,)``) and an
    infos dict; finite values; determinism and no aliasing between successive
    observations (see the module docstring).

    Raises:
        AssertionError: on the first violation, with a message saying what is wrong.
    """
    _check_common_attributes(env, "vector environment")
    n = getattr(env, "num_envs", None)
    _require(
        isinstance(n, (int, np.integer)) and not isinstance(n, bool) and n >= 1,
        f"the vector environment must have a positive integer `num_envs`, got {n!r}",
    )
    for kind in ("observation", "action"):
        single_name, batched_name = f"single_{kind}_space", f"{kind}_space"
        for name in (single_name, batched_name):
            _require(hasattr(env, name), f"the vector environment must have a `{name}` attribute")
            _check_space(getattr(env, name), f"env.{name}")
        single, batched = getattr(env, single_name), getattr(env, batched_name)
        try:
            expected = batch_space(single, int(n))
        except (TypeError, NotImplementedError):
            warnings.warn(f"cannot batch env.{single_name} {single!r}; not compared", stacklevel=2)
            continue
        _require(
            batched == expected,
            f"env.{batched_name} must equal batch_space(env.{single_name}, num_envs={n}) = "
            f"{expected}, got {batched}",
        )
    _check_reset_signature(env.reset, "env.reset")

    first = _vector_rollout(env, seed, num_steps, mutate=False)
    second = _vector_rollout(env, seed, num_steps, mutate=False)
    _compare_rollouts(first, second, _NONDETERMINISTIC.format(seed=seed))

    tracker = _AliasTracker()
    obs, _ = _vector_reset(env, "env.reset()")
    tracker.add("the observations returned by env.reset()", obs)
    where = "env.step() after env.reset()"
    obs = _vector_step(env, env.action_space.sample(), where)[0]
    tracker.add(f"the observations returned by {where}", obs)

    mutated = _vector_rollout(env, seed, num_steps, mutate=True)
    _compare_rollouts(first, mutated, _KEEPS_REFERENCE, _MUTATION_LABELS)
