"""The environments: API conformance, envelope, determinism across threads, bad input."""

import numpy as np
import pytest

import slung
from slung.envs import checker

REASONS = {
    "position error above max_position_error",
    "load angle above max_swing",
    "the vehicle went below the ground",
}


def test_single_lift_conforms():
    env = slung.envs.make("SlungSingleLift-v0")
    checker.check_env(env)
    assert env.observation_space.shape == (16,) and env.observation_space.dtype == np.float32
    assert env.action_space.shape == (3,)


def test_coop_transport_conforms():
    for n in (3, 4):
        env = slung.envs.make("SlungCoopTransport-v0", n=n)
        checker.check_parallel_env(env)
        assert env.possible_agents == [f"uav{k + 1}" for k in range(n)]
        assert env.observation_space("uav1").shape == (12 + 8 * (n - 1),)


def test_vector_env_conforms():
    env = slung.envs.VectorEnv("SlungSingleLift-v0", num_envs=3, threads=2)
    checker.check_vector_env(env)


def test_initial_observation_is_the_measured_hover():
    env = slung.envs.make("SlungSingleLift-v0")
    obs, info = env.reset(seed=1)
    # ch3_step_damped: the vehicle starts at rest at [0, 0, -10], the load hanging below.
    assert np.array_equal(obs[:3], np.array([0, 0, -10], np.float32))
    assert np.all(obs[3:10] == 0)
    assert np.array_equal(obs[10:13], obs[:3])


def test_hover_action_holds_and_the_reference_moves():
    env = slung.envs.make("SlungSingleLift-v0", action="acceleration")
    env.reset(seed=0)
    for _ in range(100):
        obs, r, te, tr, info = env.step(np.zeros(3, np.float32))
    assert not te and not tr
    # 1 s at a = 0: only the wind's drag (about 0.7 N on 2.75 kg) moves the vehicle.
    assert np.linalg.norm(obs[:3] - np.array([0, 0, -10])) < 0.5
    # The Ch. 3 reference has started its 20 m step (4 m/s at most).
    assert 0 < obs[10] < 4.0 and 0 < obs[13] <= 4.0 + 1e-6
    assert r < 0


def test_random_actions_no_nan_and_terminated_in_the_envelope():
    env = slung.envs.make("SlungSingleLift-v0")
    env.action_space.seed(5)
    ended = []
    for ep in range(3):
        obs, _ = env.reset(seed=ep)
        for step in range(4000):
            obs, r, te, tr, info = env.step(env.action_space.sample())
            assert np.all(np.isfinite(obs)) and np.isfinite(r)
            if te or tr:
                ended.append((te, tr, info.get("reason"), step))
                break
    assert len(ended) == 3
    for te, tr, reason, _ in ended:
        assert te and not tr
        # Leaving the envelope, or the taut-wire model no longer holding.
        assert reason in REASONS or "wire would push" in reason, reason


def test_coop_random_actions_terminate_cleanly():
    env = slung.envs.make("SlungCoopTransport-v0", n=3)
    for a in env.possible_agents:
        env.action_space(a).seed(3)
    obs, _ = env.reset(seed=2)
    for step in range(6000):
        acts = {a: env.action_space(a).sample() for a in env.agents}
        obs, rew, te, tr, info = env.step(acts)
        for a in obs:
            assert np.all(np.isfinite(obs[a])) and np.isfinite(rew[a])
        if any(te.values()) or any(tr.values()):
            break
    assert env.agents == []
    assert any(te.values())


def test_coop_inbox_carries_the_others_state():
    env = slung.envs.make("SlungCoopTransport-v0", n=3)
    obs, _ = env.reset(seed=0)
    assert np.all(obs["uav1"][12:] == 0)  # nothing heard yet
    hover = {a: np.array([0, 0, -env._core.share(k) * 9.81], np.float32)
             for k, a in enumerate(env.possible_agents)}
    for _ in range(10):
        obs, *_ = env.step(hover)
    o = obs["uav1"]
    # uav2 sits 1.5 m away on the circle: its relative position, heard by radio.
    rel2 = o[12:15]
    assert o[19] == 1.0 and 0 < o[18] < 0.1
    assert abs(np.linalg.norm(rel2) - 2 * 1.5 * np.sin(np.pi / 3)) < 0.05


def test_vector_env_identical_for_any_threads_and_autoresets():
    def roll(threads):
        env = slung.envs.VectorEnv("SlungSingleLift-v0", num_envs=5, threads=threads,
                                   max_episode_steps=60)
        obs, _ = env.reset(seed=11)
        rng = np.random.default_rng(0)
        out = [obs]
        flags = []
        for _ in range(150):
            a = rng.uniform(env.action_space.low, env.action_space.high).astype(np.float32)
            obs, r, te, tr, _ = env.step(a)
            out += [obs, r]
            flags.append(te | tr)
        return out, np.array(flags)

    a, fa = roll(1)
    b, fb = roll(2)
    assert all(np.array_equal(x, y) for x, y in zip(a, b))
    assert fa.any()
    # The step after an episode ended is a reset: reward 0, not done, the start observation.
    i, k = np.argwhere(fa[:-1])[0]
    r_next = a[2 + 2 * (i + 1)][k]
    obs_next = a[1 + 2 * (i + 1)][k]
    assert r_next == 0.0 and not fa[i + 1, k]
    assert np.array_equal(obs_next[:3], np.array([0, 0, -10], np.float32))


def test_vector_world_is_the_single_env():
    single = slung.envs.make("SlungSingleLift-v0")
    vec = slung.envs.VectorEnv("SlungSingleLift-v0", num_envs=2, threads=2)
    o1, _ = single.reset(seed=40)
    ov, _ = vec.reset(seed=39)
    assert np.array_equal(o1, ov[1])
    a = np.array([1.0, -2.0, -27.0], np.float32)
    for _ in range(20):
        o1, r1, *_ = single.step(a)
        ov, rv, *_ = vec.step(np.stack([a, a]))
    assert np.array_equal(o1, ov[1]) and r1 == rv[1]


@pytest.mark.parametrize(
    "action, words",
    [
        (np.zeros(2, np.float32), "shape (3,)"),
        (np.zeros(3, np.int64), "float"),
        (np.array([0, np.nan, 0], np.float32), "finite"),
        ("up", "float"),
    ],
)
def test_bad_actions_raise_value_error(action, words):
    env = slung.envs.make("SlungSingleLift-v0")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action") as e:
        env.step(action)
    assert words in str(e.value)


def test_bad_vector_and_team_actions():
    vec = slung.envs.VectorEnv("SlungSingleLift-v0", num_envs=2)
    vec.reset(seed=0)
    with pytest.raises(ValueError, match=r"shape \(2, 3\)"):
        vec.step(np.zeros((3, 3), np.float32))
    team = slung.envs.make("SlungCoopTransport-v0", n=3)
    team.reset(seed=0)
    with pytest.raises(ValueError, match="missing"):
        team.step({"uav1": np.zeros(3, np.float32)})
    with pytest.raises(ValueError, match="finite"):
        team.step({a: np.full(3, np.inf, np.float32) for a in team.agents})
    with pytest.raises(ValueError, match="unknown env"):
        slung.envs.make("SlungNothing-v0")
    with pytest.raises(ValueError, match="single-lift"):
        slung.envs.make("SlungSingleLift-v0", scenario="ch5_transport")
    with pytest.raises(TypeError, match="unknown option"):
        slung.envs.make("SlungSingleLift-v0", w_nothing=1)


@pytest.mark.parametrize("term", ["w_p", "w_v", "w_swing", "w_rate", "w_u"])
def test_reward_is_the_documented_sum(term):
    # One weight at a time: the reward is -dt times that term, computed here from the returned
    # observation (perfect sensors: the measurement is the truth at the same instant; float32).
    weights = {k: 0.0 for k in ("w_p", "w_v", "w_swing", "w_rate", "w_u")}
    weights[term] = 1.0
    env = slung.envs.make("SlungSingleLift-v0", **weights)
    env.reset(seed=0)
    m, g, dt = env._core.total_mass, env._core.g, 0.01
    rng = np.random.default_rng(1)
    checked = 0
    for k in range(300):
        a = np.array([0.2 * m * g * np.sin(0.05 * k), 0.1 * m * g * np.cos(0.03 * k),
                      -m * g * (1 + 0.05 * rng.random())])
        obs, r, te, tr, _ = env.step(a.astype(np.float32))
        assert not te
        o = obs.astype(np.float64)
        expected = {
            "w_p": np.sum((o[0:3] - o[10:13]) ** 2),
            "w_v": np.sum((o[3:6] - o[13:16]) ** 2),
            "w_swing": np.sum(o[6:8] ** 2),
            "w_rate": np.sum(o[8:10] ** 2),
            "w_u": np.sum(((a.astype(np.float32).astype(np.float64) + [0, 0, m * g]) / (m * g)) ** 2),
        }[term]
        if k > 50 and expected > 1e-4:
            assert -r / dt == pytest.approx(expected, rel=2e-3, abs=1e-6), (k, term)
            checked += 1
    assert checked > 100
