"""coxswain: trajectory-tracking control of underactuated marine surface vessels.

The simulator, the controllers (FT-ORDCL, FT-NN, PID) and the scenario reader are the Rust
crates' own (``coxswain._coxswain``); this package gives them to Python:

- :func:`run` runs a scenario (a path, TOML text or a dict of the same keys) and returns a
  :class:`RunResult` whose ``columns`` are the ``timeseries.csv`` columns as float64 arrays;
- :func:`compare` and :func:`sweep` mirror ``coxswain compare`` and ``coxswain sweep``;
- :func:`tune` runs ``coxswain tune`` and returns a :class:`TuneResult` (the history as
  arrays, the best parameters);
- :class:`Simulation` steps a scenario's closed loop from Python, with its own controller or
  with inputs the caller computes; :class:`Controller` steps a built-in controller against any
  plant; :class:`Plant` is a scenario's plant as a state derivative;
- :mod:`coxswain.gym` holds a Gymnasium environment (``pip install coxswain[gym]``);
- :mod:`coxswain.control` builds a python-control ``NonlinearIOSystem`` of the vessel
  (``pip install coxswain[control]``).

Bad scenarios raise :class:`ScenarioError` with every problem listed, one line each, as
``coxswain check`` prints them. A numerical fault in a whole run raises nothing: the result's
``status`` is ``"failed"``, its ``error`` names the time, the quantity and the state, and its
columns hold the finite rows before the fault (as ``coxswain run`` writes them).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _coxswain, sea, stats
from ._coxswain import Controller, Plant, ScenarioError, Simulation, SimulationFault

__version__: str = _coxswain.__version__

__all__ = [
    "Controller",
    "Plant",
    "RunResult",
    "ScenarioError",
    "Simulation",
    "SimulationFault",
    "compare",
    "run",
    "sea",
    "stats",
    "sweep",
    "tune",
    "TuneResult",
    "__version__",
]

ScenarioLike = Union[str, "os.PathLike[str]", Mapping[str, Any]]
ControllerLike = Union[None, str, Mapping[str, Any]]


@dataclass
class RunResult:
    """One run: what ``coxswain run`` writes, in memory.

    ``columns`` maps each ``timeseries.csv`` column name, in the CSV's order, to a 1-D float64
    array (every ``log_every``-th row; the metrics use every step). ``metrics`` is
    ``summary.json``'s ``metrics`` (``None`` where undefined; a route's ``time_per_leg`` is a
    list of floats, each leg's time). ``status`` is ``"completed"``
    or ``"failed"``; ``error`` is the fault's message or ``None``.
    """

    scenario: str
    controller: str
    status: str
    error: Optional[str]
    steps: int
    rows: int
    metrics: Dict[str, Any]
    columns: Dict[str, np.ndarray]
    units: Dict[str, str]
    last_state: Optional[Dict[str, float]] = None
    warnings: List[str] = field(default_factory=list)
    maxima: Dict[str, float] = field(default_factory=dict)

    @classmethod
    def _from(cls, d: Dict[str, Any]) -> "RunResult":
        return cls(**d)

    @property
    def completed(self) -> bool:
        """Whether the run reached the end of its duration."""
        return self.status == "completed"

    def to_pandas(self) -> Any:
        """The columns as a ``pandas.DataFrame`` (needs pandas: ``pip install pandas``)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError(
                "RunResult.to_pandas needs pandas: pip install pandas"
            ) from e
        return pd.DataFrame(self.columns)

    def __repr__(self) -> str:
        return (
            f"RunResult(scenario={self.scenario!r}, controller={self.controller!r}, "
            f"status={self.status!r}, steps={self.steps}, rows={self.rows}, "
            f"columns=[{', '.join(self.columns)}])"
        )


def run(
    scenario: ScenarioLike,
    controller: ControllerLike = None,
    log_every: int = 1,
    record: Optional[Union[str, "os.PathLike[str]"]] = None,
    force: bool = False,
) -> RunResult:
    """Runs ``scenario`` as ``coxswain run`` does.

    ``scenario`` is a path to a TOML file (an ``os.PathLike``, or a ``str`` ending in
    ``.toml``), TOML text (any other ``str``) or a dict of the same keys (nested dicts for
    tables). ``controller`` is ``None`` (the scenario's ``[controller]``), a scheme name
    (any of ``--controller``'s, e.g. ``"ft-ordcl"`` or ``"mpc"``) or a dict of
    ``[controller]`` keys layered on the scenario's. ``log_every`` keeps every K-th row.
    With ``record``, the kept rows are also recorded into that MCAP file for Foxglove or
    Lichtblick, as ``coxswain run --record`` does (``force=True`` replaces an existing file).

    Raises :class:`ScenarioError` (every problem listed) for a bad scenario or recording
    path. The interpreter is released while the run simulates: runs in several threads run
    in parallel.
    """
    return RunResult._from(
        _coxswain.run(
            scenario,
            controller,
            log_every,
            None if record is None else os.fspath(record),
            force,
        )
    )


ControllerItem = Union[str, Tuple[str, Mapping[str, Any]]]


def compare(
    scenario: ScenarioLike,
    controllers: Union[str, Sequence[ControllerItem]],
    log_every: int = 1,
    out: Optional[Union[str, "os.PathLike[str]"]] = None,
    record: Optional[Union[str, "os.PathLike[str]"]] = None,
    force: bool = False,
) -> Dict[str, Any]:
    """Runs ``scenario`` under every controller, in parallel, as ``coxswain compare`` does.

    Each item of ``controllers`` (a list, or one comma-separated ``str`` as on the command
    line) is a scheme name, ``"LABEL=FILE.toml"`` (a controller file), or a pair
    ``(label, {controller keys})``. With ``out``, the data files ``coxswain compare`` writes
    are written there (each run's ``timeseries.csv`` and ``summary.json``, ``metrics.md``,
    ``metrics.tex``, ``metrics.json``); the figures and ``report.html`` are the command
    line's. With ``record``, every run is recorded into that one MCAP file, each under
    ``/<label>/``, as ``coxswain compare --record`` does.

    Returns ``{"table": metrics.json as a dict, "markdown": metrics.md, "runs": {label:
    RunResult}, "out": out}``.
    """
    d = _coxswain.compare(
        scenario,
        controllers,
        log_every,
        None if out is None else os.fspath(out),
        None if record is None else os.fspath(record),
        force,
    )
    d["runs"] = {label: RunResult._from(r) for label, r in d["runs"].items()}
    return d


def sweep(
    path: Union[str, "os.PathLike[str]"],
    runs: Optional[int] = None,
    threads: Optional[int] = None,
    out: Optional[Union[str, "os.PathLike[str]"]] = None,
) -> Dict[str, Any]:
    """Runs the sweep file ``path`` as ``coxswain sweep`` does (its first ``runs`` runs when
    given, on ``threads`` worker threads, default one per core).

    Returns ``{"rows": runs.csv's columns (numpy arrays for numbers, lists for strings; NaN
    for undefined metrics), "summary": summary.json as a dict, "manifest": manifest.json,
    "markdown": summary.md}``. With ``out``, writes what ``coxswain sweep --out`` writes.
    """
    return _coxswain.sweep(
        os.fspath(path), runs, threads, None if out is None else os.fspath(out)
    )


TuneLike = Union[str, "os.PathLike[str]", Mapping[str, Any]]


@dataclass
class TuneResult:
    """A finished tune (docs/tune.md): what ``coxswain tune`` writes, in memory.

    ``history`` maps each ``history.csv`` column (``index``, ``generation``, one per tuned
    parameter, ``objective``, ``failures``), in its order, to a 1-D array: one entry per
    evaluation of the budget (int64 for the counts, float64 for the values; ``inf`` for an
    objective with no completed run). ``best`` maps each parameter's key to its tuned value,
    ``best_objective`` and ``best_index`` are the best evaluation's (``best_index`` is
    ``None`` when the defaults won a chance-constrained tune's certification race, their
    certificate in ``summary["certificate"]``). ``summary`` is
    ``summary.json`` (the defaults, the validation). ``paths`` maps each file written (with
    ``out``) to its path; it is empty without ``out``.
    """

    name: str
    parameters: List[str]
    history: Dict[str, np.ndarray]
    best: Dict[str, float]
    best_objective: float
    best_index: Optional[int]
    summary: Dict[str, Any]
    paths: Dict[str, str]

    def to_pandas(self) -> Any:
        """The history as a ``pandas.DataFrame`` (needs pandas: ``pip install pandas``)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("TuneResult.to_pandas needs pandas: pip install pandas") from e
        return pd.DataFrame(self.history)

    def __repr__(self) -> str:
        return (
            f"TuneResult(name={self.name!r}, evaluations={len(self.history['index'])}, "
            f"best_objective={self.best_objective!r}, best={self.best!r})"
        )


def tune(
    tunefile: TuneLike,
    out: Optional[Union[str, "os.PathLike[str]"]] = None,
    threads: Optional[int] = None,
    resume: bool = False,
    fresh: bool = False,
) -> TuneResult:
    """Tunes as ``coxswain tune`` does (docs/tune.md).

    ``tunefile`` is a tune file's path (an ``os.PathLike``, or a ``str`` ending in ``.toml``),
    TOML text, or a dict of the same keys (a ``base`` given in text or a dict is relative to
    the working directory). The evaluations run on ``threads`` worker threads (default one
    per core), with the interpreter released. Without ``out`` nothing is written; with it,
    the data outputs of ``coxswain tune --out`` are written there (``best.toml``,
    ``history.csv``, ``summary.json``, ``validation/``'s data files; the convergence figure
    and ``report.html`` are the command line's), with the journal that ``resume=True``
    continues and ``fresh=True`` discards. The same file gives the same result, bit for bit.

    Raises :class:`ScenarioError` (a ``ValueError``; every problem listed, naming the key)
    for a bad tune file, ``FileNotFoundError`` for a path that names no file.
    """
    d = _coxswain.tune(
        tunefile, None if out is None else os.fspath(out), threads, resume, fresh
    )
    d["paths"] = {k: os.fspath(v) for k, v in d["paths"].items()}
    return TuneResult(**d)
