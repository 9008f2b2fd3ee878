"""slung.envs.VectorEnv: K single-lift worlds stepped in C++ threads, Gymnasium's VectorEnv API.

Observations (K, 16) float32 and actions (K, 3) are batched numpy arrays; rewards (K,)
float64, terminated and truncated (K,) bool. World i on C++ thread i mod T: results do not
depend on T. World i after ``reset(seed=s)`` is the same as ``SingleLiftEnv.reset(seed=s + i)``.

Autoreset as Gymnasium 1.x's default (``metadata["autoreset_mode"] == "NextStep"``): after
a world's episode ends, its next ``step`` resets it (its action is ignored) and returns its
first observation with reward 0, not terminated, not truncated. Later episodes' seeds follow
from the world's first seed.
"""

from __future__ import annotations

import numpy as np

from .. import _slung
from ._common import Seeded, check_action, new_rng, seeds_from
from .single_lift import OBS_DIM, SingleLiftEnv
from .spaces import batch_space


class VectorEnv(Seeded):
    metadata = {"autoreset_mode": "NextStep", "render_modes": []}
    render_mode = None

    def __init__(self, env_id: str = "SlungSingleLift-v0", num_envs: int = 8, threads: int = 1,
                 **kwargs):
        if env_id != "SlungSingleLift-v0":
            raise ValueError(f"VectorEnv steps SlungSingleLift-v0 worlds (got {env_id!r}); "
                             "SlungCoopTransport-v0 is a parallel (multi-agent) env")
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or num_envs < 1:
            raise ValueError(f"num_envs must be an integer >= 1 (got {num_envs!r})")
        if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)) or threads < 1:
            raise ValueError(f"threads must be an integer >= 1 (got {threads!r})")
        self._single = SingleLiftEnv(**kwargs)
        self.num_envs = int(num_envs)
        self.single_observation_space = self._single.observation_space
        self.single_action_space = self._single.action_space
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._lo = self._single._lo
        self._hi = self._single._hi
        self._core = _slung._VectorCore(self._single.scenario, self._single._options,
                                        self.num_envs, int(threads))
        self._core.set_bounds(self._lo, self._hi)
        self.threads = self._core.threads
        self._shape = (self.num_envs, 3)
        self._rng = None
        self._started = False

    def reset(self, *, seed: int | list | None = None, options: dict | None = None):
        if seed is None:
            seeds = [seeds_from(self.np_random)[0] for _ in range(self.num_envs)]
        else:
            base = [int(seed) + i for i in range(self.num_envs)] if np.isscalar(seed) else list(seed)
            if len(base) != self.num_envs:
                raise ValueError(f"seed: one per world ({self.num_envs})")
            self._rng = new_rng(base[0])
            seeds = [seeds_from(new_rng(s))[0] for s in base]
        obs = np.empty((self.num_envs, OBS_DIM), np.float32)
        self._core.reset(seeds, obs)
        self._started = True
        return obs, {}

    def step(self, actions):
        if not self._started:
            raise RuntimeError("call reset() before step()")
        # The C++ side clips to the bounds and refuses non-finite values (ValueError); the
        # shape and dtype are checked here (quickly for a float ndarray of the right shape).
        a = actions
        if type(a) is not np.ndarray or a.shape != self._shape or a.dtype.kind != "f":
            a = check_action(actions, self._shape, "actions")
        obs = np.empty((self.num_envs, OBS_DIM), np.float32)
        rew = np.empty(self.num_envs, np.float64)
        term = np.empty(self.num_envs, np.bool_)
        trunc = np.empty(self.num_envs, np.bool_)
        try:
            self._core.step(a, obs, rew, term, trunc)
        except ValueError as e:
            raise ValueError(str(e)) from None
        infos = {}
        if term.any():
            reasons = np.array(self._core.reasons, dtype=object)
            infos = {"reason": np.where(term, reasons, ""), "_reason": term.copy()}
        return obs, rew, term, trunc, infos

    def render(self):
        return None

    def close(self):
        pass
