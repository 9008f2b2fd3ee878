"""Environments in Gymnasium's API (and PettingZoo's parallel API), without needing either.

    env = slung.envs.make("SlungSingleLift-v0")                # gymnasium.Env-like
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

    team = slung.envs.make("SlungCoopTransport-v0", n=3)       # PettingZoo ParallelEnv-like
    vec = slung.envs.VectorEnv("SlungSingleLift-v0", num_envs=64, threads=2)

Spaces come from gymnasium when it is installed, else from slung.envs.spaces (the same
signatures: shape, dtype, low, high, sample(), contains()). slung.envs.checker has the API
conformance checks (check_env, check_parallel_env, check_vector_env).
"""

from __future__ import annotations

from . import checker, spaces
from .coop import CoopTransportEnv
from .single_lift import SingleLiftEnv
from .vector import VectorEnv

__all__ = ["make", "registry", "SingleLiftEnv", "CoopTransportEnv", "VectorEnv", "spaces", "checker"]

registry = {
    "SlungSingleLift-v0": SingleLiftEnv,
    "SlungCoopTransport-v0": CoopTransportEnv,
}


def make(env_id: str, **kwargs):
    """A new environment by id: ``SlungSingleLift-v0`` or ``SlungCoopTransport-v0``."""
    try:
        cls = registry[env_id]
    except KeyError:
        raise ValueError(f"unknown env {env_id!r} (known: {', '.join(registry)})") from None
    return cls(**kwargs)
