"""SlungCoopTransport-v0: n multirotors carrying one load on cables (thesis Ch. 4-7), in
PettingZoo's parallel API (dicts keyed by agent name "uav1" .. "uavn").

The world is the multibody engine (Udwadia-Kalaba, exact cables): by default n vehicles of
2 kg spaced evenly on a 1.5 m circle above a 0.5 kg point load on 2 m cables, hovering at
10 m, sensors with perfect navigation, and a radio that carries every vehicle's state
broadcast (latency 0.02 s) to the others. ``scenario=`` takes any multibody scenario instead
(n must then match its vehicles). Each step is one control period (0.01 s).

Action of each agent (float, (3,), {n} NED): its force setpoint F (N), bounds x, y in
[-m g, m g], z in [-3 m g, 0] with m the vehicle's mass plus its share of the load; or with
``action="acceleration"`` a desired acceleration a, F = m (a - g e_z), bounds [-g, g].

Observation of each agent (float32, 12 + 8 (n - 1)): only its own measurement and radio inbox:
its navigation p, v (6), its load cell's force vector (3, N), the load goal minus its p (3),
then for each other vehicle (in index order) the last state message it heard: that vehicle's
p minus its own (3), its v (3), the message's age (s) and 1 (0 and zeros before one arrived).

Reward (the same for every agent): -dt (w_p |p_L - goal|^2 + w_swing |(p_L - centroid)_xy|^2
+ w_u mean_k |u_k|^2) with p_L the load, the goal its start plus ``target_offset`` (default
[5, 0, 0] m), the centroid of the vehicles, u_k the normalised deviation from hover; defaults
w_p = 1, w_swing = 1, w_u = 0.01. Terminated (all agents): the load farther than
max_load_error (15 m) from the goal, two vehicles closer than min_separation (0.3 m), a body
below ground_z (0), or the model failing; truncated at the scenario's duration or
max_episode_steps.
"""

from __future__ import annotations

import math
import os
import tempfile

import numpy as np

from .. import _slung
from .._api import load
from ._common import Seeded, check_action, new_rng, seeds_from
from .spaces import Box

_OPTION_KEYS = (
    "w_p",
    "w_swing",
    "w_u",
    "max_load_error",
    "min_separation",
    "ground_z",
    "wind_range",
    "termination_penalty",
)


def team_scenario_yaml(n: int, mass: float = 2.0, load_mass: float = 0.5, radius: float = 1.5,
                       length: float = 2.0, altitude: float = 10.0, duration: float = 60.0) -> str:
    """A multibody scenario of n vehicles evenly on a circle above one point load."""
    if n < 2:
        raise ValueError(f"n must be >= 2 (got {n})")
    if not 0 < radius < length:
        raise ValueError("radius must be in (0, length)")
    drop = math.sqrt(length * length - radius * radius)
    z_load = -altitude + drop
    uavs, cables = [], []
    for k in range(n):
        a = 2 * math.pi * k / n
        p = [radius * math.cos(a), radius * math.sin(a), -altitude]
        uavs.append(
            f"  - {{mass: {mass!r}, autopilot: {{mode: attitude}}, drag: {{quadratic: 0.06}}, "
            f"initial: {{p: [{p[0]!r}, {p[1]!r}, {p[2]!r}]}}}}"
        )
        cables.append(f"  - {{from: uav{k + 1}, to: load, length: {length!r}}}")
    return "\n".join(
        [
            f"name: coop_transport_{n}",
            f'description: "SlungCoopTransport-v0: {n} multirotors carrying one load"',
            "model: multibody",
            "sim:",
            f"  duration: {duration!r}",
            "  dt: 0.001",
            "uavs:",
            *uavs,
            "load:",
            "  kind: point",
            f"  mass: {load_mass!r}",
            f"  initial: {{p: [0, 0, {z_load!r}]}}",
            "cables:",
            *cables,
            "controller:",
            "  type: none",
            "  period: 0.01",
            "log:",
            "  rate_hz: 50",
            "",
        ]
    )


class CoopTransportEnv(Seeded):
    """PettingZoo-style parallel environment (see the module's docstring)."""

    metadata = {"render_modes": [], "name": "SlungCoopTransport-v0", "is_parallelizable": True}
    render_mode = None

    def __init__(self, n: int = 3, scenario: str | None = None, set: dict | None = None,
                 action: str = "force", max_episode_steps: int | None = None,
                 target_offset=(5.0, 0.0, 0.0), **options):
        if scenario is None:
            self._dir = tempfile.TemporaryDirectory(prefix="slung_coop_")
            path = os.path.join(self._dir.name, f"coop_transport_{int(n)}.yaml")
            with open(path, "w") as f:
                f.write(team_scenario_yaml(int(n)))
            scenario = path
        self.scenario = load(scenario, set=set)
        if self.scenario.family != "multibody":
            raise ValueError(f"SlungCoopTransport-v0 needs a multibody scenario ({self.scenario.name})")
        if self.scenario.vehicles != n:
            raise ValueError(f"n = {n} but {self.scenario.name} has {self.scenario.vehicles} vehicles")
        if action not in ("force", "acceleration"):
            raise ValueError(f"action must be 'force' or 'acceleration' (got {action!r})")
        o = _slung._CoopOptions()
        o.acceleration = action == "acceleration"
        o.target_offset = np.asarray(target_offset, dtype=np.float64)
        for k, v in options.items():
            if k not in _OPTION_KEYS:
                raise TypeError(f"unknown option {k!r} (options: {', '.join(_OPTION_KEYS)})")
            setattr(o, k, float(v))
        o.max_steps = int(max_episode_steps or 0)
        self._core = _slung._CoopCore(self.scenario, o)
        self.n = self._core.n
        self.possible_agents = [f"uav{k + 1}" for k in range(self.n)]
        self.agents: list[str] = []
        self._obs_dim = self._core.obs_dim
        g = 9.81
        self._obs_spaces, self._act_spaces, self._bounds = {}, {}, {}
        for k, name in enumerate(self.possible_agents):
            if o.acceleration:
                lo = np.array([-g, -g, -g], np.float32)
                hi = np.array([g, g, g], np.float32)
            else:
                w = self._core.share(k) * g
                lo = np.array([-w, -w, -3 * w], np.float32)
                hi = np.array([w, w, 0.0], np.float32)
            self._act_spaces[name] = Box(lo, hi, dtype=np.float32)
            self._obs_spaces[name] = Box(-np.inf, np.inf, shape=(self._obs_dim,), dtype=np.float32)
            self._bounds[name] = (lo.astype(np.float64), hi.astype(np.float64))
        self._rng = None

    @property
    def num_agents(self) -> int:
        return len(self.agents)

    @property
    def max_num_agents(self) -> int:
        return len(self.possible_agents)

    def observation_space(self, agent: str):
        return self._obs_spaces[agent]

    def action_space(self, agent: str):
        return self._act_spaces[agent]

    def _split(self, flat: np.ndarray) -> dict:
        return {a: flat[k].copy() for k, a in enumerate(self.possible_agents)}

    def reset(self, seed: int | None = None, options: dict | None = None):
        if seed is not None:
            self._rng = new_rng(seed)
        world_seed = seeds_from(self.np_random)[0]
        flat = np.empty((self.n, self._obs_dim), np.float32)
        self._core.reset(world_seed, flat)
        self.agents = list(self.possible_agents)
        infos = {a: {"t": self._core.t} for a in self.agents}
        return self._split(flat), infos

    def step(self, actions: dict):
        if not self.agents:
            raise RuntimeError("call reset() before step() (the episode has ended)")
        if not isinstance(actions, dict):
            raise ValueError("actions must be a dict keyed by agent name")
        missing = [a for a in self.agents if a not in actions]
        extra = [a for a in actions if a not in self.agents]
        if missing or extra:
            raise ValueError(f"actions must have one entry per live agent {self.agents} "
                             f"(missing {missing}, unknown {extra})")
        a = np.empty((self.n, 3), np.float64)
        for k, name in enumerate(self.possible_agents):
            lo, hi = self._bounds[name]
            a[k] = np.clip(check_action(actions[name], (3,), f"action of {name}"), lo, hi)
        flat = np.empty((self.n, self._obs_dim), np.float32)
        rew = np.empty(self.n, np.float64)
        terminated, truncated = self._core.step(a, flat, rew)
        live = list(self.agents)
        obs = self._split(flat)
        rewards = {x: float(rew[k]) for k, x in enumerate(self.possible_agents) if x in live}
        terms = {x: bool(terminated) for x in live}
        truncs = {x: bool(truncated) for x in live}
        info = {"t": self._core.t}
        if terminated:
            info["reason"] = self._core.reason
        infos = {x: dict(info) for x in live}
        if terminated or truncated:
            self.agents = []
        return {x: obs[x] for x in live}, rewards, terms, truncs, infos

    def render(self):
        return None

    def close(self):
        pass
