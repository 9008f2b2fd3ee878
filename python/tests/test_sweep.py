"""slung.sweep on local threads and on a Dask LocalCluster, against `slung sweep`; merge."""

import json
import os
import signal
import time

import pytest

import slung
from conftest import run_cli


def per_run(d):
    # Every field of every run but wall_time_s (a timing of the machine).
    return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in d["per_run"]]


TALLY = ("scenario", "runs", "successes", "success_rate", "success_rate_ci95", "overrides")


@pytest.fixture(scope="module")
def cli_sweep(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "sweep"
    run_cli(cli, "sweep", "ch8_recovery", "--seeds", "8", "--first-seed", "4", "--jobs", "2",
            "--set", "wind.mean=[-4,0,0]", "--out", str(out))
    return json.loads((out / "sweep.json").read_text())


def test_local_threads_match_cli(cli_sweep, tmp_path):
    got = slung.sweep("ch8_recovery", 8, first_seed=4, set={"wind.mean": [-4, 0, 0]},
                      out=tmp_path / "py")
    assert per_run(got) == per_run(cli_sweep)
    assert {k: got[k] for k in TALLY} == {k: cli_sweep[k] for k in TALLY}
    on_disk = json.loads((tmp_path / "py" / "sweep.json").read_text())
    assert per_run(on_disk) == per_run(cli_sweep)


def test_bad_input_fails_before_any_task():
    with pytest.raises(slung.ScenarioError):
        slung.sweep("ch8_recovery", 4, set={"fw.mass": -1})
    with pytest.raises(ValueError):
        slung.sweep("ch8_recovery", -1)


def test_dask_local_cluster_matches_cli_and_survives_a_killed_worker(cli_sweep):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None, silence_logs=40) as cluster, \
            distributed.Client(cluster) as client:
        got = slung.sweep("ch8_recovery", 8, first_seed=4, set={"wind.mean": [-4, 0, 0]},
                          client=client)
        assert per_run(got) == per_run(cli_sweep)
        assert {k: got[k] for k in TALLY} == {k: cli_sweep[k] for k in TALLY}

        # Kill one worker's process while a sweep runs: its tasks are run again elsewhere,
        # the sweep completes, nothing lost or duplicated.
        local = slung.sweep("ch8_recovery", 24, first_seed=100)
        import threading

        result = {}

        def go():
            result["d"] = slung.sweep("ch8_recovery", 24, first_seed=100, client=client)

        th = threading.Thread(target=go)
        th.start()
        # Wait until the workers are busy with this sweep, then kill one.
        for _ in range(200):
            if any(client.processing().values()):
                break
            time.sleep(0.02)
        pids = client.run(os.getpid)
        victim = sorted(pids.values())[0]
        os.kill(victim, signal.SIGKILL)
        th.join(timeout=300)
        assert not th.is_alive()
        d = result["d"]
        seeds = [r["seed"] for r in d["per_run"]]
        assert seeds == list(range(100, 124))
        assert per_run(d) == per_run(local)
        # The worker really died (its nanny started a new process).
        client.wait_for_workers(2, timeout=60)
        assert victim not in client.run(os.getpid).values()


def test_merge_of_shards_equals_the_whole(cli, tmp_path):
    whole = slung.sweep("ch8_recovery", 6)
    for i in (1, 2, 3):
        run_cli(cli, "sweep", "ch8_recovery", "--seeds", "6", "--shard", f"{i}/3",
                "--out", str(tmp_path / f"s{i}"))
    merged = slung.merge([tmp_path / "s3", tmp_path / "s1", tmp_path / "s2"], out=tmp_path / "m")
    assert per_run(merged) == per_run(whole)
    with pytest.raises(ValueError, match="missing shards 3/3"):
        slung.merge([tmp_path / "s1", tmp_path / "s2"])
    with pytest.raises(ValueError, match="given twice"):
        slung.merge([tmp_path / "s1", tmp_path / "s1", tmp_path / "s2", tmp_path / "s3"])
