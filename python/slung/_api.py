"""slung.load, slung.run, slung.Simulation and slung.Result."""

from __future__ import annotations

import json
import os
from typing import Any, Mapping

import numpy as np

from . import _slung
from .errors import RunError, ScenarioError

__all__ = ["load", "run", "Simulation", "Result", "scenarios"]


def _override_text(key: str, value: Any) -> str:
    # "--set KEY=VALUE": a YAML value, so lists and numbers read as in a scenario file.
    if isinstance(value, bool):
        v = "true" if value else "false"
    elif isinstance(value, (int, float, np.integer, np.floating)):
        v = repr(float(value)) if isinstance(value, (float, np.floating)) else str(int(value))
    elif isinstance(value, (list, tuple, np.ndarray)):
        v = json.dumps([float(x) if isinstance(x, (float, np.floating)) else x for x in list(value)],
                       separators=(",", ":"))
    else:
        v = str(value)
    return f"{key}={v}"


def scenarios() -> list[str]:
    """The names of the bundled scenarios (``slung list``)."""
    return list(_slung.bundled_scenarios())


def load(name_or_path: str, set: Mapping[str, Any] | None = None, seed: int | None = None):
    """Read a scenario: a bundled name (``"ch3_step"``) or a path to a .yaml file.

    ``set`` overrides keys as ``slung run --set`` does (``{"load.mass": 0.3,
    "uavs[1].mass": 2.5}``); ``seed`` replaces the scenario's seed. Bad input raises
    :class:`slung.ScenarioError` with ``.file``, ``.line``, ``.key`` and the CLI's message.
    """
    if not isinstance(name_or_path, (str, os.PathLike)):
        raise TypeError(f"load() needs a scenario name or path (got {type(name_or_path).__name__})")
    overrides = [_override_text(k, v) for k, v in (set or {}).items()]
    s = -1 if seed is None else _seed(seed)
    return _slung._load(os.fspath(name_or_path), overrides, s)


def _seed(seed: Any) -> int:
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, (int, np.integer)):
        raise TypeError(f"seed must be an integer (got {seed!r})")
    if seed < 0:
        raise ValueError(f"seed must be >= 0 (got {seed})")
    return int(seed)


def _scenario(scenario_or_name, seed=None):
    if isinstance(scenario_or_name, _slung.Scenario):
        if seed is None or int(seed) == scenario_or_name.seed:
            return scenario_or_name
        return _slung._with_seed(scenario_or_name, _seed(seed))
    return load(scenario_or_name, seed=seed)


class Result:
    """A finished run.

    - ``log``: every LOGS.md column name -> numpy float64 array (one value per log row);
    - ``summary``: summary.json as a dict (``summary["status"]`` is ``"ok"`` or ``"failed"``);
    - ``events``: summary.json's events (list of dicts); ``metrics``: its metrics;
    - ``ok``, ``error``, ``out`` (the run folder, or None).
    """

    def __init__(self, ok, error, summary_text, metrics, log, out=None):
        self.ok = bool(ok)
        self.error = error
        self.summary = json.loads(summary_text)
        self.metrics = dict(metrics)
        self.log = log
        self.out = out

    @property
    def status(self) -> str:
        return self.summary["status"]

    @property
    def events(self) -> list:
        return list(self.summary.get("events", []))

    @property
    def columns(self) -> list[str]:
        return list(self.log.keys())

    def to_pandas(self):
        """The log as a pandas DataFrame indexed by time (needs pandas)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the machine
            raise ImportError("Result.to_pandas() needs pandas (Debian: python3-pandas)") from e
        df = pd.DataFrame(self.log)
        if "t" in df.columns:
            df = df.set_index("t", drop=False)
        return df

    def __repr__(self):
        rows = len(next(iter(self.log.values()))) if self.log else 0
        return f"<slung.Result {self.summary.get('scenario')} {self.status}: {rows} rows>"


def convert(
    run_dir: str | os.PathLike,
    to: str = "mcap",
    out: str | os.PathLike | None = None,
    compression: str = "zstd",
) -> str:
    """Write a run folder in another format, as ``slung convert DIR --to mcap`` does (the same
    bytes): ``run_dir/run.mcap`` unless ``out`` names the file. Returns the path written.
    ``compression`` is ``"zstd"``, ``"lz4"`` or ``"none"``. Raises :class:`RunFolderError` for a
    folder that is not a complete run folder (docs/mcap.md has the channels)."""
    if to != "mcap":
        raise ValueError(f"to must be 'mcap', not {to!r}")
    d = os.fspath(run_dir)
    o = os.path.join(d, "run.mcap") if out is None else os.fspath(out)
    _slung._convert_mcap(d, o, compression)
    return o


def _with_mcap(out: str, mcap: bool, compression: str) -> None:
    if mcap:
        convert(out, compression=compression)


def _check_mcap(out, mcap: bool) -> None:
    if mcap and out is None:
        raise ValueError("mcap=True needs out=DIR (run.mcap is written into the run folder)")


def run(
    scenario_or_name,
    seed: int | None = None,
    out: str | os.PathLike | None = None,
    mcap: bool = False,
    mcap_compression: str = "zstd",
) -> Result:
    """Run a scenario to its end, as ``slung run`` does (the same driver, without the GIL).

    ``out=DIR`` also writes the run folder (log.csv, summary.json, scenario.yaml), and with
    ``mcap=True`` ``DIR/run.mcap`` (as ``slung run --mcap``). A run that fails (non-finite
    state, broken invariant) returns a Result with ``ok == False`` and
    ``summary["status"] == "failed"``, like the CLI's exit code 1.
    """
    _check_mcap(out, mcap)
    sc = _scenario(scenario_or_name, seed)
    o = "" if out is None else os.fspath(out)
    s = _slung._Session(sc, {}, True)
    ok, error, summary, metrics = s.finish(o)
    _with_mcap(o, mcap, mcap_compression)
    return Result(ok, error, summary, metrics, s.take_log(), out=o or None)


class Simulation:
    """A run stepped from Python, with the truth and each vehicle's measurement in between.

    ``Simulation(scenario, seed=None)``; ``step(n=1)`` advances n physics steps (``dt``);
    ``step_control()`` one control period; ``t``; ``truth(k)`` (dict: p, v, a, R, q, omega_b,
    wire_n, tension, cable_force, load_offset, battery_soc); ``positions``, ``velocities``,
    ``attitudes``, ``tensions`` (all vehicles); ``load_position``; ``measurement(k)``;
    ``set_controller(k, obj)`` where ``obj.update(t, measurement, inbox) -> setpoint`` runs at
    the scenario's control rate through the same Controller interface as the C++ controllers
    (optional ``obj.start(context)`` once). ``finish(out=None) -> Result`` runs to the end.

    A setpoint is a force [Fx, Fy, Fz] (N, {n}, including what holds the weight), a
    ``slung.Setpoint``, or a dict with ``force`` (and ``yaw``, ``hold_yaw``, ``release``) or
    ``attitude`` [w, x, y, z] and ``thrust`` (N). A controller that raises stops the run: the
    step raises :class:`slung.RunError` with its traceback and ``finish()`` reports
    ``status == "failed"``.
    """

    def __init__(self, scenario, seed: int | None = None, record_log: bool = True):
        self._scenario = _scenario(scenario, seed)
        self._record = record_log
        self._controllers: dict[int, Any] = {}
        self._reported = False
        self._new_session()

    def _new_session(self):
        self._s = _slung._Session(self._scenario, self._controllers, self._record)
        self._reported = False

    # -- set-up -------------------------------------------------------------------------------
    @property
    def scenario(self):
        return self._scenario

    def reset(self, seed: int | None = None):
        """Back to t = 0 (with a new seed if given); the controllers set stay."""
        if seed is not None:
            self._scenario = _scenario(self._scenario, seed)
        self._new_session()
        return self

    def set_controller(self, vehicle: int, obj) -> None:
        """Fly vehicle ``vehicle`` (0-based) with ``obj`` (None: the scenario's controller again).
        Only at t = 0 (after construction or reset())."""
        if not isinstance(vehicle, (int, np.integer)) or not 0 <= vehicle < self.vehicles:
            raise IndexError(f"no vehicle {vehicle!r} (the scenario has {self.vehicles})")
        if self._s.tick != 0:
            raise RuntimeError("set_controller() only at t = 0: call reset() first")
        if obj is None:
            self._controllers.pop(int(vehicle), None)
        else:
            if not callable(getattr(obj, "update", None)):
                raise TypeError("a controller needs a method update(t, measurement, inbox)")
            self._controllers[int(vehicle)] = obj
        self._new_session()

    # -- stepping -----------------------------------------------------------------------------
    def _check(self):
        if self._s.failed and not self._reported:
            self._reported = True
            raise RunError(self._s.error)

    def step(self, n: int = 1) -> int:
        """Advance ``n`` physics steps (fewer at the end); returns the steps taken."""
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0:
            raise ValueError(f"step(n): n must be an integer >= 0 (got {n!r})")
        taken = self._s.step(int(n))
        self._check()
        return taken

    def step_control(self) -> int:
        """Advance one control period."""
        taken = self._s.step_control()
        self._check()
        return taken

    def finish(
        self, out: str | os.PathLike | None = None, mcap: bool = False, mcap_compression: str = "zstd"
    ) -> Result:
        """Run to the end and return the Result (``out=DIR`` writes the run folder; with
        ``mcap=True`` also ``DIR/run.mcap``)."""
        _check_mcap(out, mcap)
        o = "" if out is None else os.fspath(out)
        ok, error, summary, metrics = self._s.finish(o)
        _with_mcap(o, mcap, mcap_compression)
        self._reported = True
        return Result(ok, error, summary, metrics, self._s.log(), out=o or None)

    # -- state --------------------------------------------------------------------------------
    @property
    def t(self) -> float:
        return self._s.t

    @property
    def tick(self) -> int:
        return self._s.tick

    @property
    def dt(self) -> float:
        return self._s.dt

    @property
    def control_period(self) -> float:
        return self._s.dt * self._s.control_every

    @property
    def done(self) -> bool:
        """True at the end of the scenario or after a failure."""
        return self._s.finished or self._s.tick >= self._s.total_steps

    @property
    def failed(self) -> bool:
        return self._s.failed

    @property
    def error(self) -> str:
        return self._s.error

    @property
    def vehicles(self) -> int:
        return self._s.vehicles

    @property
    def columns(self) -> list[str]:
        return list(self._s.columns)

    def log(self) -> dict:
        """The log rows so far: column name -> numpy float64 array."""
        return self._s.log()

    def truth(self, k: int) -> dict:
        return self._s.truth(int(k))

    def measurement(self, k: int):
        """What vehicle k's agent knows now (a copy): slung.Measurement."""
        return self._s.measurement(int(k))

    @property
    def positions(self) -> np.ndarray:
        """(vehicles, 3) true positions {n} (m)."""
        return np.array([self._s.truth(k)["p"] for k in range(self.vehicles)])

    @property
    def velocities(self) -> np.ndarray:
        return np.array([self._s.truth(k)["v"] for k in range(self.vehicles)])

    @property
    def attitudes(self) -> np.ndarray:
        """(vehicles, 4) quaternions q_nb [w, x, y, z]."""
        return np.array([self._s.truth(k)["q"] for k in range(self.vehicles)])

    @property
    def tensions(self) -> np.ndarray:
        """(vehicles,) cable tension at each vehicle's load cell (N)."""
        return np.array([self._s.truth(k)["tension"] for k in range(self.vehicles)])

    @property
    def load_position(self) -> np.ndarray:
        """The load's position {n} (m) (the net's in the recovery family)."""
        return np.asarray(self._s.load_position())

    def __repr__(self):
        return f"<slung.Simulation {self._scenario.name} t={self.t:.3f} s>"
