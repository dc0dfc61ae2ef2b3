"""ridelab from Python: the fuzzy engine, scenarios and studies, roads and analyses.

    >>> import ridelab
    >>> fis = ridelab.Fis("data/paper.fis")
    >>> fis.evaluate([0.1, -0.2, 0.0])                 # one input row -> one value per output
    >>> s = ridelab.Scenario.load("data/paper.toml")
    >>> s["vehicle.body_mass_kg"] = 800                 # validated at once, as the CLI would
    >>> runs = s.run()
    >>> runs["fuzzy"].metrics["ride"]["iso2631_aw_m_s2"]  # the names of metrics.json

The numbers are the command line's, bit for bit: the same library computes them. Errors of
the library arrive as FisError and ScenarioError with the file, line and key they are about.
See docs/python.md.
"""

from __future__ import annotations

import math
import numbers
import os
import tomllib
from typing import Any, Dict, Iterator, List, Optional, Sequence, Tuple, Union

import sys

try:
    import numpy as np
except ModuleNotFoundError as _missing:  # a pyenv or a venv of its own, without numpy
    raise ModuleNotFoundError(
        f"ridelab needs numpy, which {sys.executable} does not have: run Debian's "
        "/usr/bin/python3 (its python3-numpy is what make build installs), or install numpy "
        "into this interpreter (docs/python.md)") from _missing

from ._errors import FisError, ScenarioError

try:
    from . import _ridelab
except ImportError as _unloadable:  # another interpreter than the one it was built for
    raise ImportError(
        f"ridelab's extension (build/python/ridelab/_ridelab*.so) is built for Debian's "
        f"/usr/bin/python3 and does not load into {sys.executable} (Python "
        f"{sys.version.split()[0]}): {_unloadable}. Run /usr/bin/python3 (docs/python.md)"
    ) from _unloadable
from . import road

__version__: str = _ridelab.__version__

__all__ = [
    "Fis",
    "FisError",
    "Scenario",
    "ScenarioError",
    "SystemRun",
    "Study",
    "analyze",
    "builtin_profiles",
    "kinds",
    "reproduce",
    "road",
    "simulate",
]

PathLike = Union[str, "os.PathLike[str]"]


def _path(p: Any, what: str = "path") -> str:
    """A path argument as text; a NUL byte is refused as open() refuses it."""
    text = os.fspath(p)
    if isinstance(text, bytes):
        text = os.fsdecode(text)
    if "\0" in text:
        raise ValueError(f"{what}: embedded null byte")
    if not text:
        raise ValueError(f"{what}: empty")
    return text


def _whole(value: Any, what: str, allow_none: bool = False) -> Optional[int]:
    """An integer argument: a bool, a float or a string is a TypeError naming it."""
    if value is None and allow_none:
        return None
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{what}: expected a whole number, got {type(value).__name__}")
    return int(value)


def _numbers(x: Any, what: str) -> np.ndarray:
    """`x` as an array of numbers for the extension: anything else (None, strings, objects,
    complex numbers) is a TypeError naming `what`, not a NaN or pybind11's signature list."""
    try:
        a = np.asarray(x)
    except (TypeError, ValueError) as e:
        if "inhomogeneous" in str(e):  # a ragged list: a shape error, as the extension's
            raise ValueError(f"{what}: expected a 1-D or 2-D array of numbers with rows of "
                             f"one length ({e})") from None
        raise TypeError(f"{what}: expected numbers, got {type(x).__name__} ({e})") from None
    if a.dtype.kind not in "biuf":
        if a.dtype == object:
            kinds = sorted({type(v).__name__ for v in np.ravel(a)[:1000]})
        elif a.dtype.kind in "US":
            kinds = [f"str ({a.dtype})"]
        else:
            kinds = [str(a.dtype)]
        raise TypeError(f"{what}: expected numbers (float or int), got "
                        f"{', '.join(kinds) or a.dtype}")
    return a


class Fis:
    """A fuzzy inference system read from a MATLAB .fis file or from its text.

    ``Fis(path_or_text)``: a string holding ``[System]`` is the text of a .fis file, any other
    string or path-like is the path of one; bytes are the text in UTF-8 (other bytes: FisError).
    """

    def __init__(self, path_or_text: Union[PathLike, bytes]) -> None:
        if isinstance(path_or_text, bytes):
            try:
                path_or_text = path_or_text.decode("utf-8")
            except UnicodeDecodeError as e:
                message = (f"not UTF-8 text: byte {e.start} is {path_or_text[e.start:e.start + 1]!r}"
                           " (a .fis file is text)")
                raise FisError(f"<bytes>: {message}", "<bytes>", 0, message) from None
        if isinstance(path_or_text, str) and "[System]" in path_or_text:
            self._fis = _ridelab._Fis.parse(path_or_text, "<text>")
        elif isinstance(path_or_text, (str, os.PathLike)):
            self._fis = _ridelab._Fis.read(_path(path_or_text))
        else:
            raise TypeError("Fis(): expected a path or the text of a .fis file, got "
                            + type(path_or_text).__name__)

    @property
    def name(self) -> str:
        """The [System] Name."""
        return self._fis.name

    @property
    def type(self) -> str:
        """"mamdani" or "sugeno"."""
        return self._fis.type

    @property
    def inputs(self) -> List[Dict[str, Any]]:
        """Each input: {"name", "range": (min, max), "terms": [{"name", "type", "params"}]}."""
        return self._fis.inputs

    @property
    def outputs(self) -> List[Dict[str, Any]]:
        """Each output, as `inputs`."""
        return self._fis.outputs

    @property
    def rules(self) -> List[str]:
        """Each rule in words: "if deflection is PM and velocity is PM and acceleration is ZE
        then force is ZE" (with " (weight 0.5)" when its weight is not 1)."""
        return self._fis.rules

    def evaluate(self, x: Any, centroid: str = "sampled", points: int = 101,
                 out_of_range: str = "clamp", threads: Optional[int] = None) -> np.ndarray:
        """The outputs for the inputs `x`: shape (n_inputs,) gives (n_outputs,), shape
        (n, n_inputs) gives (n, n_outputs); float64 always (other dtypes and non-contiguous
        arrays are converted).

        centroid: "sampled" (MATLAB's: `points` points over the output range) or "exact" (the
        continuous integral). out_of_range: "clamp" (the nearest end of the input's range) or
        "as_is" (MATLAB's: the membership functions at the value itself). threads: None or 1
        evaluates on this thread, k on k threads, 0 on every core; the GIL is released and the
        numbers do not depend on it. A row with a NaN or infinite input gives NaNs; a row that
        fires no rule gives the midpoint of the output range, as MATLAB does.
        """
        points = _whole(points, "points")
        if not 2 <= points <= _ridelab.MAX_POINTS:
            raise ValueError(f"points: expected 2 ... {_ridelab.MAX_POINTS}, got {points}")
        return self._fis.evaluate(_numbers(x, "x"), centroid, points, out_of_range,
                                  _threads(threads))

    def rule_strengths(self, x: Any, out_of_range: str = "clamp",
                       threads: Optional[int] = None) -> np.ndarray:
        """The firing strength of each rule (its weight included): shape (n_rules,) or
        (n, n_rules), for `x` as in evaluate()."""
        return self._fis.rule_strengths(_numbers(x, "x"), out_of_range, _threads(threads))

    def write(self, path: PathLike) -> None:
        """Writes the FIS as a .fis file (through a temporary file of its own renamed into
        place). An existing path that is not a regular file (a directory, a symbolic link, a
        device) is refused with ValueError; an I/O failure is OSError."""
        target = _path(path)
        try:
            self._fis.write(target)
        except RuntimeError as e:
            raise OSError(str(e)) from None

    def text(self) -> str:
        """The FIS as the text of a .fis file."""
        return self._fis.text()

    def __str__(self) -> str:
        return self._fis.describe()

    def __repr__(self) -> str:
        return (f"<ridelab.Fis {self.name!r}: {self.type}, {len(self.inputs)} inputs, "
                f"{len(self.outputs)} outputs, {len(self.rules)} rules>")


def _threads(threads: Any) -> Optional[int]:
    t = _whole(threads, "threads", allow_none=True)
    if t is not None and not 0 <= t <= 256:
        raise ValueError(f"threads: expected 0 (every core) ... 256, got {t}")
    return t


def _toml_literal(value: Any) -> str:
    """A Python value as the TOML text of an override."""
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        v = float(value)
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(value, str):
        out = '"'
        for ch in value:
            if ch in '"\\':
                out += "\\" + ch
            elif ord(ch) < 0x20 or ord(ch) == 0x7F:
                out += "\\u%04x" % ord(ch)
            else:
                out += ch
        return out + '"'
    if isinstance(value, np.ndarray) and value.ndim == 0:
        return _toml_literal(value.item())
    if isinstance(value, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_toml_literal(v) for v in value) + "]"
    raise TypeError(f"a scenario value must be a number, a bool, a string or a list of them, "
                    f"not {type(value).__name__}")


class _Controller:
    """One controller's keys: ``s.controllers["pid"]["kp"]``."""

    def __init__(self, scenario: "Scenario", selector: str) -> None:
        self._s = scenario
        self._sel = selector

    def __getitem__(self, key: str) -> Any:
        return self._s[f"controllers.{self._sel}.{key}"]

    def __setitem__(self, key: str, value: Any) -> None:
        self._s[f"controllers.{self._sel}.{key}"] = value

    def keys(self) -> List[str]:
        return list(self._s._table_at(f"controllers.{self._sel}").keys())

    def __repr__(self) -> str:
        return f"<ridelab controller {self._sel!r}: {self._s._table_at('controllers.' + self._sel)}>"


class _Controllers:
    """The scenario's controllers, by name or 0-based position."""

    def __init__(self, scenario: "Scenario") -> None:
        self._s = scenario

    def names(self) -> List[str]:
        return list(self._s._info["controllers"])

    def __getitem__(self, key: Union[str, int]) -> _Controller:
        names = self.names()
        if isinstance(key, int):
            if not -len(names) <= key < len(names):
                raise KeyError(f"controllers: no controller {key} (the scenario has "
                               f"{len(names)})")
            return _Controller(self._s, str(key % len(names)))
        if key not in names:
            raise KeyError(f"controllers: no controller named {key!r} (the scenario's are "
                           f"{', '.join(names)})")
        return _Controller(self._s, key)

    def __iter__(self) -> Iterator[str]:
        return iter(self.names())

    def __len__(self) -> int:
        return len(self.names())

    def __contains__(self, name: object) -> bool:
        return name in self.names()


class SystemRun:
    """One controller's run: `trace` (column name -> numpy array, the columns of
    traces/NAME.csv), `metrics` (the controller's entry of metrics.json: "systems" -> NAME) and
    `frame` (the trace as a pandas.DataFrame, None when pandas is not installed or traces were
    not asked for)."""

    def __init__(self, name: str, trace: Optional[Dict[str, np.ndarray]],
                 metrics: Dict[str, Any]) -> None:
        self.name = name
        self.trace = trace
        self.metrics = metrics
        self.frame = None
        if trace is not None:
            try:
                import pandas  # optional
            except ImportError:
                pass
            else:
                self.frame = pandas.DataFrame(trace)

    def __repr__(self) -> str:
        return f"<ridelab.SystemRun {self.name!r}: {self.metrics.get('samples', 0)} samples>"


class Study(dict):
    """The runs of a scenario by controller name (a dict of SystemRun), with the whole of
    metrics.json but its figures (`metrics`) and Tables 2 and 3 as lists of rows (`table2`:
    system, signal, max, min, width; `table3`: system, signal, reduction_percent)."""

    metrics: Dict[str, Any]
    table2: List[Dict[str, Any]]
    table3: List[Dict[str, Any]]


def _study(result: Tuple[Any, Any, Any, Any], traces: bool) -> Study:
    metrics, columns, table2, table3 = result
    out = Study()
    for name, m in metrics.get("systems", {}).items():
        out[name] = SystemRun(name, columns.get(name) if traces else None, m)
    # in the scenario's order (metrics.json sorts its keys; Table 2 has the scenario's)
    order = list(dict.fromkeys(row["system"] for row in table2))
    out = Study({k: out[k] for k in order if k in out})
    out.metrics = metrics
    out.table2 = table2
    out.table3 = table3
    return out


class Scenario:
    """A scenario file, read and validated as `ridelab simulate` reads it, with edits.

    Keys are the file's dotted keys: ``s["vehicle.body_mass_kg"]``, ``s["road.kind"]``,
    ``s["controllers.pid.kp"]`` (a controller by name or 0-based position), or through
    ``s.controllers["pid"]["kp"]``. Setting a key validates the scenario with the edit at once
    and raises ScenarioError (the edit is then not kept); the file itself is never written.
    """

    def __init__(self, path: PathLike, overrides: Sequence[Tuple[str, str]] = ()) -> None:
        self._path = _path(path)
        self._overrides: List[Tuple[str, str]] = list(overrides)
        self._info = _ridelab.check_scenario(self._path, self._overrides)
        self._doc: Optional[Dict[str, Any]] = None

    @classmethod
    def load(cls, path: PathLike) -> "Scenario":
        """Reads and validates the scenario file at `path` (ScenarioError when it is not
        valid)."""
        return cls(path)

    @property
    def path(self) -> str:
        return self._path

    @property
    def name(self) -> str:
        return self._info["name"]

    @property
    def description(self) -> str:
        return self._info["description"]

    @property
    def overrides(self) -> List[Tuple[str, str]]:
        """The edits made so far: (dotted key, TOML value)."""
        return list(self._overrides)

    @property
    def controllers(self) -> _Controllers:
        return _Controllers(self)

    @property
    def input_files(self) -> List[str]:
        """Every file the scenario reads (itself, its .fis files, road profile...)."""
        return list(self._info["input_files"])

    def text(self) -> str:
        """The scenario as TOML text with the edits applied and its file paths made absolute,
        so that it runs from any folder (comments are not kept)."""
        return _ridelab.scenario_text(self._path, self._overrides)

    def _document(self) -> Dict[str, Any]:
        if self._doc is None:
            self._doc = tomllib.loads(self.text())
        return self._doc

    def _table_at(self, key: str) -> Any:
        parts = key.split(".")
        node: Any = self._document()
        for i, part in enumerate(parts):
            where = ".".join(parts[:i + 1])
            if i == 1 and parts[0] == "controllers" and isinstance(node, list):
                names = self.controllers.names()
                index = names.index(part) if part in names else (
                    int(part) if part.isdigit() else -1)
                if not 0 <= index < len(node):
                    raise KeyError(f"{where}: no such controller (the scenario's are "
                                   f"{', '.join(names)})")
                node = node[index]
                continue
            if not isinstance(node, dict) or part not in node:
                raise KeyError(f"{where}: not set in the scenario file (its default applies)")
            node = node[part]
        return node

    def __getitem__(self, key: str) -> Any:
        """The value of a dotted key as the file (with the edits) sets it; KeyError when the
        file leaves it at its default."""
        return self._table_at(key)

    def get(self, key: str, default: Any = None) -> Any:
        try:
            return self[key]
        except KeyError:
            return default

    def __contains__(self, key: object) -> bool:
        return isinstance(key, str) and self.get(key, _MISSING) is not _MISSING

    def __setitem__(self, key: str, value: Any) -> None:
        literal = _toml_literal(value)
        edits = [(k, v) for (k, v) in self._overrides if k != key] + [(key, literal)]
        info = _ridelab.check_scenario(self._path, edits)  # ScenarioError: the edit is dropped
        self._overrides = edits
        self._info = info
        self._doc = None

    def keys(self) -> List[str]:
        """The dotted keys the file sets (controllers by name)."""
        out: List[str] = []

        def walk(prefix: str, node: Any) -> None:
            for k, v in node.items():
                if isinstance(v, dict):
                    walk(prefix + k + ".", v)
                elif k == "controllers" and prefix == "" and isinstance(v, list):
                    for name, table in zip(self.controllers.names(), v):
                        walk(f"controllers.{name}.", table)
                else:
                    out.append(prefix + k)

        walk("", self._document())
        return out

    def run(self, traces: bool = True) -> Study:
        """Simulates every controller as `ridelab simulate` does (no files written): a Study,
        the runs by controller name."""
        return _study(_ridelab.run_scenario(self._path, self._overrides, traces, False), traces)

    def modes(self) -> Dict[str, Any]:
        """The passive vehicle's modes, as `ridelab modes` prints them: {"model", "modes":
        [{"frequency_hz", "damped_frequency_hz", "damping_ratio", "shape", "participation"}]}
        (frequency_hz the damped system's natural frequency; damping_ratio None for a rigid
        mode, docs/vehicles.md)."""
        return _ridelab.modes(self._path, self._overrides)

    def frontier(self, signal: str = "", r_force: float = 0.0) -> Dict[str, Any]:
        """The H2-optimal comfort-travel frontier of the scenario's vehicle on its ISO 8608
        road, with the scenario's controllers simulated and placed against it: frontier.json of
        `ridelab frontier` (keys "passive", "optimal_passive", "controllers" with
        "aw_excess_percent", "notes", ...), plus "points" and "passive_curve" as arrays
        (travel_rms_m, aw_m_s2, ...) for plotting. signal: the comfort signal ("" = the floor);
        r_force: the force penalty (0 = the default rule). docs/frontier.md."""
        return _ridelab.frontier(self._path, self._overrides, signal, float(r_force))

    def __repr__(self) -> str:
        edits = f", {len(self._overrides)} edits" if self._overrides else ""
        return (f"<ridelab.Scenario {self.name!r} ({self._path}): "
                f"{', '.join(self.controllers.names())}{edits}>")


_MISSING = object()


def simulate(path: PathLike, traces: bool = True) -> Study:
    """``Scenario.load(path).run(traces)``."""
    return Scenario.load(path).run(traces)


def reproduce() -> Dict[str, Any]:
    """The paper's study (data/paper.toml), as `ridelab reproduce` runs it: {"table2": rows,
    "table3": rows, "comparison": rows (system, signal, stat, paper, ridelab,
    difference_percent, note), "metrics": metrics.json, "runs": the Study}."""
    path = _ridelab.paper_scenario()
    result = _ridelab.run_scenario(path, [], True, True)
    study = _study(result, True)
    return {"table2": study.table2, "table3": study.table3,
            "comparison": study.metrics.get("paper_comparison", []),
            "metrics": study.metrics, "runs": study}


def builtin_profiles() -> List[str]:
    """The names of the shaker test profiles ridelab ships (data/profiles)."""
    return list(_ridelab.builtin_profiles())


def kinds() -> Dict[str, List[str]]:
    """Every kind a scenario can choose, by family ("vehicle", "road", "controller",
    "actuator"), as `ridelab scenario kinds --format json` lists them."""
    return {family: list(names) for family, names in _ridelab.kinds()}


def analyze(accel: Any, dt: float, profiles: Optional[Sequence[str]] = None,
            velocity: Any = None, **options: float) -> Dict[str, Any]:
    """What `ridelab analyze` reports for one acceleration record [m/s^2] sampled every `dt`
    seconds: ISO 2631-1 a_w and VDV, RMS, peak and crest factors, and the packaging analyses
    (PSD in g^2/Hz against the truck profiles, SRS, fatigue damage, equivalent test time;
    "cargo_protection"), with the spectra as arrays under "spectra".

    profiles: names of shipped profiles (builtin_profiles()) or .toml files; None: all shipped.
    velocity: the velocity [m/s] the acceleration is the rate of, as long as accel (a trace's
    body_velocity_m_s): the RMS, a_w and VDV then come from each period's mean acceleration, as
    a simulation's own metrics do (`ridelab analyze --velocity-column`); None: the samples.
    options: psd_segment, srs_q, fds_q, fatigue_b, rms_window_s, critical_delta_v_m_s,
    critical_acceleration_g (the [metrics] keys). A record too short for the packaging
    analyses gets "cargo_protection_note" instead, unless profiles or options were given (then
    it is a ValueError)."""
    if isinstance(profiles, (str, os.PathLike)):
        profiles = [profiles]
    names = [os.fspath(p) for p in (profiles or [])]
    checked: Dict[str, float] = {}
    for key, value in options.items():
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
            raise TypeError(f"{key}: expected a number, got {type(value).__name__}")
        checked[key] = float(value)
    if isinstance(dt, (bool, np.bool_)) or not isinstance(dt, numbers.Real):
        raise TypeError(f"dt: expected a number, got {type(dt).__name__}")
    return _ridelab.analyze(accel, velocity, float(dt), names, profiles is None, checked)
