"""SlungSingleLift-v0: one multirotor with its suspended load (thesis Ch. 2-3), Gymnasium API.

The world is a single-lift scenario (default ``ch3_step_damped``: Table 3.1's vehicle, 2.5 kg,
a 0.25 kg load on a 4.2 m wire, unknown constant wind [1.5, 3, 0] m/s, a 20 m step at
4 m/s). Each ``step(action)`` is one control period (0.01 s) of the vehicle's agent, with the
action as its autopilot setpoint.

Action (float, shape (3,), {n} NED):
    ``action="force"`` (default): the desired rotor force F (N), including what holds the
    weight; bounds x, y in [-m g, m g], z in [-2 m g, 0] with m the vehicle + load mass.
    ``action="acceleration"``: a desired acceleration a (m/s^2), F = m (a - g e_z); bounds
    x, y in [-g, g], z in [-g, g]. Actions outside the bounds are clipped.

Observation (float32, shape (16,)): what the agent measures: navigation p (3, m) and v (3,
m/s), encoder load angles phi_L, theta_L (2, rad) and rates (2, rad/s), then the reference
p_ref (3) and v_ref (3) from the scenario's Ch. 3 reference model (3.71)-(3.75) (the
vehicle's start position and zero when the scenario has no backstepping controller).

Reward per step, with dt the control period and the truth of the world:
    r = -dt (w_p |p - p_ref|^2 + w_v |v - v_ref|^2 + w_swing (phi_L^2 + theta_L^2)
             + w_rate (dphi_L^2 + dtheta_L^2) + w_u |(F + m g e_z) / (m g)|^2)
defaults w_p = 1, w_v = 0.1, w_swing = 10, w_rate = 1, w_u = 0.01; minus
``termination_penalty`` (default 0) on termination.

Terminated (the envelope): |p - p_ref| > max_position_error (10 m), |phi_L| or |theta_L| >
max_swing (1.0 rad), the vehicle below ground_z (0: NED z > 0), or the model stops holding
(the taut-wire model would need the wire to push; non-finite state): ``info["reason"]`` says
which. Truncated at the scenario's duration or after max_episode_steps.

``reset(seed=...)`` draws the world's seed (sensor noise, turbulence) from the env's
generator; ``wind_range=r`` also adds U(-r, r) m/s to the mean wind's x and y each episode.
"""

from __future__ import annotations

import numpy as np

from .. import _slung
from .._api import load
from ._common import Seeded, check_action, new_rng, seeds_from
from .spaces import Box

OBS_DIM = 16

_OPTION_KEYS = (
    "w_p",
    "w_v",
    "w_swing",
    "w_rate",
    "w_u",
    "max_position_error",
    "max_swing",
    "ground_z",
    "wind_range",
    "termination_penalty",
)


def _options(action: str, max_episode_steps, kw) -> "_slung._SingleLiftOptions":
    o = _slung._SingleLiftOptions()
    if action not in ("force", "acceleration"):
        raise ValueError(f"action must be 'force' or 'acceleration' (got {action!r})")
    o.acceleration = action == "acceleration"
    for k, v in kw.items():
        if k not in _OPTION_KEYS:
            raise TypeError(f"unknown option {k!r} (options: {', '.join(_OPTION_KEYS)})")
        v = float(v)
        if not np.isfinite(v):
            raise ValueError(f"{k} must be finite")
        setattr(o, k, v)
    o.max_steps = int(max_episode_steps or 0)
    return o


def action_bounds(acceleration: bool, m: float, g: float):
    if acceleration:
        return (np.array([-g, -g, -g], np.float32), np.array([g, g, g], np.float32))
    w = m * g
    return (np.array([-w, -w, -2 * w], np.float32), np.array([w, w, 0.0], np.float32))


class SingleLiftEnv(Seeded):
    """Gymnasium-style single-lift environment (see the module's docstring)."""

    metadata = {"render_modes": [], "name": "SlungSingleLift-v0"}
    render_mode = None

    def __init__(
        self,
        scenario: str = "ch3_step_damped",
        set: dict | None = None,
        action: str = "force",
        max_episode_steps: int | None = None,
        **options,
    ):
        self.scenario = load(scenario, set=set)
        if self.scenario.family != "single_lift":
            raise ValueError(
                f"SlungSingleLift-v0 needs a single-lift scenario ({self.scenario.name} is "
                f"{self.scenario.family})"
            )
        self._options = _options(action, max_episode_steps, options)
        self._core = _slung._SingleLiftCore(self.scenario, self._options)
        lo, hi = action_bounds(self._options.acceleration, self._core.total_mass, self._core.g)
        self.action_space = Box(lo, hi, dtype=np.float32)
        self.observation_space = Box(-np.inf, np.inf, shape=(OBS_DIM,), dtype=np.float32)
        self._lo, self._hi = lo.astype(np.float64), hi.astype(np.float64)
        self._rng = None
        self._started = False

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        if seed is not None:
            self._rng = new_rng(seed)
        world_seed = seeds_from(self.np_random)[0]
        obs = np.empty(OBS_DIM, np.float32)
        self._core.reset(world_seed, obs)
        self._started = True
        return obs, {"t": self._core.t, "world_seed": world_seed}

    def step(self, action):
        if not self._started:
            raise RuntimeError("call reset() before step()")
        a = np.clip(check_action(action, (3,)), self._lo, self._hi)
        obs = np.empty(OBS_DIM, np.float32)
        r, terminated, truncated = self._core.step(a, obs)
        info = {"t": self._core.t}
        if terminated:
            info["reason"] = self._core.reason
        if terminated or truncated:
            self._started = False
        return obs, float(r), bool(terminated), bool(truncated), info

    def render(self):
        return None

    def close(self):
        pass
