"""slung from Python: the simulator of K. Klausen's thesis (multirotors with suspended loads,
teams, fixed-wing net recovery) with numpy results, your own controllers in Python, and
Gymnasium-style environments.

    import slung
    r = slung.run("ch3_step", seed=1)          # the same run as `slung run ch3_step --seed 1`
    r.log["uav1.p.x"]                          # numpy float64, bit-identical to log.csv
    sim = slung.Simulation("ch3_step")
    sim.set_controller(0, my_controller)       # obj.update(t, measurement, inbox) -> setpoint
    sim.step(1000)

Frames are NED ({n}: x north, y east, z down), SI units, as in LOGS.md.
"""

import os as _os

from . import _slung
from .errors import RunError, RunFolderError, ScenarioError
from ._api import Result, Simulation, convert, load, run, scenarios
from ._slung import Measurement, Message, Scenario, Setpoint, controller_types, data_dir
from .sweep import merge, sweep

__all__ = [
    "load",
    "run",
    "convert",
    "Simulation",
    "Result",
    "Scenario",
    "Setpoint",
    "Measurement",
    "Message",
    "ScenarioError",
    "RunError",
    "RunFolderError",
    "sweep",
    "merge",
    "scenarios",
    "controller_types",
    "data_dir",
    "envs",
]

__version__ = "0.1.0"


def _find_data():
    # The data folder (bundled scenarios, report viewer): build/share/slung beside
    # build/python/slung in the build tree, P/share/slung for an installed
    # P/lib/python3*/dist-packages/slung. SLUNG_SCENARIOS still wins (slung/io/data_dir.hpp).
    here = _os.path.dirname(_os.path.abspath(__file__))
    for up in (2, 4):
        d = _os.path.normpath(_os.path.join(here, *([".."] * up), "share", "slung"))
        if _os.path.isdir(_os.path.join(d, "scenarios")):
            _slung._add_data_dir(d)


_find_data()

from . import envs  # noqa: E402  (needs the data folder)
