"""Tests of slung.envs.checker on small toy environments written here.

A correct toy Env, ParallelEnv and VectorEnv pass their checker without warnings; each
broken variant (one defect each) fails with an AssertionError whose message names the
defect.  The `slung` package itself is not imported: python/slung/envs is loaded by path.
"""

import importlib
import importlib.util
import pathlib
import sys
import warnings

import numpy as np
import pytest

def load_envs_module(name):
    """slung.envs.<name> from the built package (PYTHONPATH=build/python)."""
    return importlib.import_module(f"slung.envs.{name}")


spaces = load_envs_module("spaces")
checker = load_envs_module("checker")
Box, Discrete, Dict = spaces.Box, spaces.Discrete, spaces.Dict


def passes_cleanly(check, env):
    """Run a checker with warnings turned into errors."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check(env)


# ============================================================================ Env


class ToyEnv:
    """A correct Env: a noisy 3-d point pushed by a Box action, with a Dict-free Box obs."""

    metadata = {"render_modes": []}

    def __init__(self, max_steps=20):
        self.render_mode = None
        self.max_steps = max_steps
        self.observation_space = Box(-10.0, 10.0, shape=(3,), dtype=np.float32)
        self.action_space = Box(-1.0, 1.0, shape=(3,), dtype=np.float32)
        self._np_random = None
        self._state = np.zeros(3, dtype=np.float32)
        self._t = 0

    def _obs(self):
        return self._state.copy()

    def reset(self, *, seed=None, options=None):
        if seed is not None or self._np_random is None:
            self._np_random = np.random.default_rng(seed)
        self._state[:] = self._np_random.uniform(-1.0, 1.0, 3)
        self._t = 0
        return self._obs(), {}

    def step(self, action):
        self._state += 0.5 * np.asarray(action, dtype=np.float32)
        self._state += self._np_random.normal(0.0, 0.1, 3).astype(np.float32)
        np.clip(self._state, -10.0, 10.0, out=self._state)
        self._t += 1
        distance = float(np.linalg.norm(self._state))
        return self._obs(), -distance, distance > 9.0, self._t >= self.max_steps, {"t": self._t}

    def close(self):
        pass


class DictObsEnv(ToyEnv):
    """A correct Env with a Dict observation (a Box and a Discrete)."""

    def __init__(self):
        super().__init__()
        self.observation_space = Dict(
            {"position": Box(-10.0, 10.0, shape=(3,), dtype=np.float32), "phase": Discrete(4)}
        )

    def _obs(self):
        return {"position": self._state.copy(), "phase": np.int64(self._t % 4)}


class WrongDtypeEnv(ToyEnv):
    def _obs(self):
        return self._state.astype(np.float64)


class FourTupleEnv(ToyEnv):
    def step(self, action):
        obs, reward, terminated, truncated, info = super().step(action)
        return obs, reward, terminated or truncated, info


class UnseededEnv(ToyEnv):
    """Ignores the seed: a fresh entropy-seeded generator at every reset."""

    def reset(self, *, seed=None, options=None):
        return super().reset(seed=None if seed is None else int(np.random.SeedSequence().entropy % 2**32))


class AliasingEnv(ToyEnv):
    """Returns its internal state buffer (updated in place by step)."""

    def _obs(self):
        return self._state


class ReadsLastObsEnv(ToyEnv):
    """Returns fresh arrays but restarts each step from (a copy of) the array it returned
    last time, so a caller overwriting that array changes the next observation."""

    def reset(self, *, seed=None, options=None):
        obs, info = super().reset(seed=seed, options=options)
        self._last = obs
        return obs, info

    def step(self, action):
        self._state = self._last.copy()
        obs, *rest = super().step(action)
        self._last = obs
        return (obs, *rest)


class WritesIntoLastObsEnv(ReadsLastObsEnv):
    """Uses the array it returned last time as its state and updates it in place."""

    def step(self, action):
        self._state = self._last
        obs, *rest = ToyEnv.step(self, action)
        self._last = obs
        return (obs, *rest)


class NaNObsEnv(ToyEnv):
    def _obs(self):
        obs = self._state.copy()
        if self._t == 2:
            obs[1] = np.nan
        return obs


class ResetWithoutInfoEnv(ToyEnv):
    def reset(self, *, seed=None, options=None):
        return super().reset(seed=seed, options=options)[0]


class StepInfoNoneEnv(ToyEnv):
    def step(self, action):
        return (*super().step(action)[:4], None)


class IntFlagEnv(ToyEnv):
    def step(self, action):
        obs, reward, terminated, truncated, info = super().step(action)
        return obs, reward, int(terminated), truncated, info


class NaNRewardEnv(ToyEnv):
    def step(self, action):
        obs, _, terminated, truncated, info = super().step(action)
        return obs, float("nan"), terminated, truncated, info


class ArrayRewardEnv(ToyEnv):
    def step(self, action):
        obs, reward, terminated, truncated, info = super().step(action)
        return obs, np.array([reward]), terminated, truncated, info


class OutOfBoundsEnv(ToyEnv):
    def _obs(self):
        return self._state + np.float32(50.0)


class NoOptionsEnv(ToyEnv):
    def reset(self, *, seed=None):
        return super().reset(seed=seed)


class NoRenderModeEnv(ToyEnv):
    def __init__(self):
        super().__init__()
        del self.render_mode


class NoObservationSpaceEnv(ToyEnv):
    def __init__(self):
        super().__init__()
        del self.observation_space


def test_correct_env_passes():
    assert checker.check_env(ToyEnv()) is None
    passes_cleanly(checker.check_env, ToyEnv())
    passes_cleanly(checker.check_env, DictObsEnv())
    passes_cleanly(checker.check_env, ToyEnv(max_steps=1))  # truncates after one step


@pytest.mark.parametrize(
    "env_class, message",
    [
        (WrongDtypeEnv, r"dtype float64, its space .* has dtype float32"),
        (FourTupleEnv, r"must return a 5-tuple .* got a 4-tuple"),
        (UnseededEnv, r"non-deterministic environment"),
        (AliasingEnv, r"shares memory with"),
        (ReadsLastObsEnv, r"keeps a reference to the observations"),
        (WritesIntoLastObsEnv, r"reset\(seed=123, options=None\) was modified in place"),
        (NaNObsEnv, r"contain\(s\) NaN or infinity"),
        (ResetWithoutInfoEnv, r"reset\(seed=123, options=None\) must return a tuple \(obs, info\)"),
        (StepInfoNoneEnv, r"the info must be a dict, got NoneType"),
        (IntFlagEnv, r"`terminated` must be a bool"),
        (NaNRewardEnv, r"reward is NaN"),
        (ArrayRewardEnv, r"reward must be a python float"),
        (OutOfBoundsEnv, r"outside its space"),
        (NoOptionsEnv, r"must accept a `options` keyword"),
        (NoRenderModeEnv, r"render_mode"),
        (NoObservationSpaceEnv, r"observation_space"),
    ],
)
def test_broken_env_fails(env_class, message):
    with pytest.raises(AssertionError, match=message):
        checker.check_env(env_class())


def test_env_with_non_space_action_space_fails():
    env = ToyEnv()
    env.action_space = (-1.0, 1.0)
    with pytest.raises(AssertionError, match=r"env.action_space must be an instance of"):
        checker.check_env(env)


def test_env_render_mode_must_be_declared():
    env = ToyEnv()
    env.render_mode = "human"
    with pytest.raises(AssertionError, match=r"not in metadata\['render_modes'\]"):
        checker.check_env(env)


# ============================================================================ ParallelEnv


class ToyParallelEnv:
    """A correct ParallelEnv: agents on a plane moved by Discrete(3) actions; agent
    uav_0 terminates after 3 steps, all are truncated after max_steps."""

    metadata = {"render_modes": [], "name": "toy_parallel_v0"}

    def __init__(self, num_agents=3, max_steps=6):
        self.render_mode = None
        self.max_steps = max_steps
        self.possible_agents = [f"uav_{i}" for i in range(num_agents)]
        self.agents = []
        self._index = {agent: i for i, agent in enumerate(self.possible_agents)}
        self._observation_spaces = {
            a: Box(-5.0, 5.0, shape=(2,), dtype=np.float32) for a in self.possible_agents
        }
        self._action_spaces = {a: Discrete(3) for a in self.possible_agents}
        self._pos = np.zeros((num_agents, 2), dtype=np.float32)  # one buffer for all agents
        self._rng = np.random.default_rng()

    def observation_space(self, agent):
        return self._observation_spaces[agent]

    def action_space(self, agent):
        return self._action_spaces[agent]

    def _obs(self, agent):
        return self._pos[self._index[agent]].copy()

    def reset(self, seed=None, options=None):
        self._rng = np.random.default_rng(seed)
        self.agents = list(self.possible_agents)
        self._pos[:] = self._rng.uniform(-1.0, 1.0, self._pos.shape)
        self._t = 0
        return {a: self._obs(a) for a in self.agents}, {a: {} for a in self.agents}

    def step(self, actions):
        live = list(actions)
        for agent, action in actions.items():
            row = self._pos[self._index[agent]]
            row += 0.5 * (float(action) - 1.0) + self._rng.normal(0.0, 0.05, 2).astype(np.float32)
        np.clip(self._pos, -5.0, 5.0, out=self._pos)
        self._t += 1
        observations = {a: self._obs(a) for a in live}
        rewards = {a: -float(np.abs(self._pos[self._index[a]]).sum()) for a in live}
        terminations = {a: a == "uav_0" and self._t >= 3 for a in live}
        truncations = {a: self._t >= self.max_steps for a in live}
        infos = {a: {} for a in live}
        self.agents = [a for a in live if not (terminations[a] or truncations[a])]
        return observations, rewards, terminations, truncations, infos

    def close(self):
        pass


class ParallelWrongDtype(ToyParallelEnv):
    def _obs(self, agent):
        return super()._obs(agent).astype(np.float64)


class ParallelFourTuple(ToyParallelEnv):
    def step(self, actions):
        obs, rewards, terminations, truncations, infos = super().step(actions)
        return obs, rewards, {a: terminations[a] or truncations[a] for a in obs}, infos


class ParallelUnseeded(ToyParallelEnv):
    def reset(self, seed=None, options=None):
        return super().reset(seed=None, options=options)


class ParallelRowViews(ToyParallelEnv):
    """Returns views into its position buffer (disjoint between agents, but reused by step)."""

    def _obs(self, agent):
        return self._pos[self._index[agent]]


class ParallelSharedObs(ToyParallelEnv):
    """Gives every agent the same array object (a fresh one per call)."""

    def reset(self, seed=None, options=None):
        obs, infos = super().reset(seed=seed, options=options)
        shared = self._pos.mean(axis=0)
        return {a: shared for a in obs}, infos


class ParallelNaNObs(ToyParallelEnv):
    def _obs(self, agent):
        obs = super()._obs(agent)
        if self._t == 2 and agent == "uav_1":
            obs[0] = np.nan
        return obs


class ParallelResetWithoutInfos(ToyParallelEnv):
    def reset(self, seed=None, options=None):
        return super().reset(seed=seed, options=options)[0]


class ParallelInfoMissingAgent(ToyParallelEnv):
    def step(self, actions):
        obs, rewards, terminations, truncations, infos = super().step(actions)
        infos.pop("uav_2", None)
        return obs, rewards, terminations, truncations, infos


class ParallelDeadAgentStays(ToyParallelEnv):
    def step(self, actions):
        result = super().step(actions)
        self.agents = list(result[0])  # forgets to drop finished agents
        return result


class ParallelFreshSpaces(ToyParallelEnv):
    def observation_space(self, agent):
        return Box(-5.0, 5.0, shape=(2,), dtype=np.float32)


def test_correct_parallel_env_passes():
    assert checker.check_parallel_env(ToyParallelEnv()) is None
    passes_cleanly(checker.check_parallel_env, ToyParallelEnv())
    passes_cleanly(checker.check_parallel_env, ToyParallelEnv(num_agents=1, max_steps=2))


@pytest.mark.parametrize(
    "env_class, message",
    [
        (ParallelWrongDtype, r"observation of 'uav_0' has dtype float64"),
        (ParallelFourTuple, r"must return a 5-tuple .* got a 4-tuple"),
        (ParallelUnseeded, r"non-deterministic environment"),
        (ParallelRowViews, r"shares memory with"),
        (ParallelSharedObs, r"observation of 'uav_1' .* shares memory with .* 'uav_0'"),
        (ParallelNaNObs, r"observation of 'uav_1' contain\(s\) NaN"),
        (ParallelResetWithoutInfos, r"must return a tuple \(obs, info\)"),
        (ParallelInfoMissingAgent, r"the infos must be keyed by the agents live"),
        (ParallelDeadAgentStays, r"still lists agents that terminated or truncated: \['uav_0'\]"),
        (ParallelFreshSpaces, r"must return the same space object"),
    ],
)
def test_broken_parallel_env_fails(env_class, message):
    with pytest.raises(AssertionError, match=message):
        checker.check_parallel_env(env_class())


# ============================================================================ VectorEnv


class ToyVectorEnv:
    """A correct VectorEnv of ToyEnv-like sub-envs, each autoresetting after 4 steps."""

    metadata = {"render_modes": [], "autoreset_mode": "SameStep"}

    def __init__(self, num_envs=4):
        self.render_mode = None
        self.num_envs = num_envs
        self.single_observation_space = Box(-10.0, 10.0, shape=(3,), dtype=np.float32)
        self.single_action_space = Box(-1.0, 1.0, shape=(3,), dtype=np.float32)
        self.observation_space = spaces.batch_space(self.single_observation_space, num_envs)
        self.action_space = spaces.batch_space(self.single_action_space, num_envs)
        self._state = np.zeros((num_envs, 3), dtype=np.float32)
        self._t = np.zeros(num_envs, dtype=np.int64)
        self._rng = np.random.default_rng()

    def _obs(self):
        return self._state.copy()

    def reset(self, *, seed=None, options=None):
        self._rng = np.random.default_rng(seed)
        self._state[:] = self._rng.uniform(-1.0, 1.0, self._state.shape)
        self._t[:] = 0
        return self._obs(), {}

    def step(self, actions):
        self._state += 0.5 * actions + self._rng.normal(0.0, 0.1, self._state.shape).astype(np.float32)
        np.clip(self._state, -10.0, 10.0, out=self._state)
        self._t += 1
        rewards = -np.linalg.norm(self._state, axis=1).astype(np.float64)
        terminated = np.linalg.norm(self._state, axis=1) > 9.0
        truncated = self._t >= 4
        obs = self._obs()
        done = terminated | truncated
        if done.any():  # autoreset the finished sub-envs for the next step
            self._state[done] = self._rng.uniform(-1.0, 1.0, (int(done.sum()), 3))
            self._t[done] = 0
        return obs, rewards, terminated, truncated, {}

    def close(self):
        pass


class VectorWrongDtype(ToyVectorEnv):
    def _obs(self):
        return self._state.astype(np.float64)


class VectorFourTuple(ToyVectorEnv):
    def step(self, actions):
        obs, rewards, terminated, truncated, infos = super().step(actions)
        return obs, rewards, terminated | truncated, infos


class VectorUnseeded(ToyVectorEnv):
    def reset(self, *, seed=None, options=None):
        return super().reset(seed=None, options=options)


class VectorAliasing(ToyVectorEnv):
    def _obs(self):
        return self._state


class VectorNaNObs(ToyVectorEnv):
    def _obs(self):
        obs = super()._obs()
        if self._t[0] == 2:
            obs[0, 0] = np.inf
        return obs


class VectorStepInfosNone(ToyVectorEnv):
    def step(self, actions):
        return (*super().step(actions)[:4], None)


class VectorResetWithoutInfos(ToyVectorEnv):
    def reset(self, *, seed=None, options=None):
        return super().reset(seed=seed, options=options)[0]


class VectorWrongRewardShape(ToyVectorEnv):
    def step(self, actions):
        obs, rewards, terminated, truncated, infos = super().step(actions)
        return obs, rewards[:, None], terminated, truncated, infos


class VectorIntFlags(ToyVectorEnv):
    def step(self, actions):
        obs, rewards, terminated, truncated, infos = super().step(actions)
        return obs, rewards, terminated, truncated.astype(np.int8), infos


class VectorUnbatchedSpace(ToyVectorEnv):
    def __init__(self):
        super().__init__()
        self.observation_space = self.single_observation_space


def test_correct_vector_env_passes():
    assert checker.check_vector_env(ToyVectorEnv()) is None
    passes_cleanly(checker.check_vector_env, ToyVectorEnv())
    passes_cleanly(checker.check_vector_env, ToyVectorEnv(num_envs=1))


@pytest.mark.parametrize(
    "env_class, message",
    [
        (VectorWrongDtype, r"observations have dtype float64"),
        (VectorFourTuple, r"must return a 5-tuple .* got a 4-tuple"),
        (VectorUnseeded, r"non-deterministic environment"),
        (VectorAliasing, r"shares memory with"),
        (VectorNaNObs, r"contain\(s\) NaN or infinity"),
        (VectorStepInfosNone, r"the infos must be a dict, got NoneType"),
        (VectorResetWithoutInfos, r"must return a tuple \(obs, info\)"),
        (VectorWrongRewardShape, r"rewards must be a floating array of shape \(4,\)"),
        (VectorIntFlags, r"truncations must be a bool array"),
        (VectorUnbatchedSpace, r"observation_space must equal batch_space"),
    ],
)
def test_broken_vector_env_fails(env_class, message):
    with pytest.raises(AssertionError, match=message):
        checker.check_vector_env(env_class())


# ============================================================================ helpers


def test_data_equivalence():
    eq = checker.data_equivalence
    assert eq({"a": np.array([1.0, np.nan])}, {"a": np.array([1.0, np.nan])})
    assert not eq(np.zeros(2, np.float32), np.zeros(2, np.float64))
    assert not eq(1.0, np.float64(1.0))  # types must match
    assert eq(1.0, 1.0 + 1e-9) and not eq(1.0, 1.0 + 1e-9, exact=True)
    assert not eq([1, 2], [1, 2, 3]) and eq((True, "x"), (True, "x"))
