"""cabin from Python: a vehicle cabin heat balance and moist-air HVAC, the same engine and
the same results as the `cabin` command line (play, sweep, keys, cycles).

    import cabin
    trace, summary = cabin.play(cycle="udds", set={"ambient.t_c": 35})
    print(trace.select("time_s", "t_cabin_c").tail(), summary["t_cabin_final_c"])

DataFrames are polars (Arrow memory), built from the engine's numbers in memory. Errors are
``ValueError`` with cabin's one-line message, e.g.
``ValueError: --set ambient.t_c=90: ambient.t_c = 90 is out of range (allowed -40 to 55)``.
"""

import json
import numbers
import os
import warnings

import polars as pl

from . import _native

try:  # numpy's bool is not a bool, nor Integral; refused as a count like bool.
    from numpy import bool_ as np_bool
except ImportError:  # numpy is optional
    np_bool = bool

__all__ = ["play", "sweep", "keys", "cycles", "CabinWarning"]


class CabinWarning(UserWarning):
    """What the command line warns of on standard error (a key the run's mode does not
    read, a weather file's filled hours, …), through Python's ``warnings``."""


def _warn(lines, stacklevel=3):
    """Each line as a CabinWarning, pointing at the caller of play or sweep (`stacklevel`
    counts from here: 2 is play or sweep, 3 their caller; 4 through `_call`)."""
    for line in lines:
        text = line[len("warning: "):] if line.startswith("warning: ") else line
        warnings.warn(text, CabinWarning, stacklevel=stacklevel)


def _call(f, *args):
    """A native call: its warnings issued before its error is raised (a run that fails
    after warning of a key it does not read says both)."""
    try:
        return f(*args)
    except ValueError as e:
        if len(e.args) == 2 and isinstance(e.args[1], list):
            _warn(e.args[1], stacklevel=4)
            raise ValueError(e.args[0]) from None
        raise


def _value(v):
    """A Python value as `--set KEY=VALUE` writes it: numpy's scalars as the numbers they are
    (repr(np.float64(35.0)) is "np.float64(35.0)", str(np.bool_(False)) "False")."""
    if isinstance(v, (bool, np_bool)):
        return "true" if v else "false"
    if isinstance(v, numbers.Integral):
        return str(int(v))
    if isinstance(v, numbers.Real):
        return repr(float(v))
    # A list-valued key's value (`vehicle.gear_ratios`): a list, a tuple or a numpy array as
    # the TOML array it is (str(np.array([4., 2., 1.])) is "[4. 2. 1.]"; userpass16 #10).
    if hasattr(v, "tolist") and not isinstance(v, (str, bytes)):
        v = v.tolist()
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    return str(v)


def _sets(set):
    if set is None:
        return []
    if isinstance(set, bytes):
        set = os.fsdecode(set)
    # A dict, or any mapping of keys to values (a pandas Series).
    if hasattr(set, "items") and not isinstance(set, str):
        return [f"{k}={_value(v)}" for k, v in set.items()]
    if isinstance(set, str):
        # One string: KEY=VALUE, or several separated by ";" or newlines (as the FMU's
        # `set`), not its characters.
        return [s.strip() for s in set.replace("\n", ";").split(";") if s.strip()]
    return [str(s) for s in set]


def _whole(name, v, least, of="", one=""):
    """A count the command line takes as a whole number: refused, as there, when it is not
    one (2.9 laps used to run 2). `of`, `one`: what it counts, for the message ("of worker
    threads", "worker thread")."""
    # numbers.Integral: numpy's integers too (np.int64 is not an int).
    whole = isinstance(v, numbers.Integral) or (isinstance(v, float) and v.is_integer())
    if isinstance(v, (bool, np_bool)) or not whole:
        raise ValueError(f"{name}={v!r}: give a whole number{of}")
    if v < least:
        raise ValueError(f"{name}={v!r}: give at least {least}{one}")
    if v >= 2**64:  # the command line's clap refuses it too; int() would overflow
        raise ValueError(f"{name}={v!r}: number too large (at most {2**64 - 1})")
    return int(v)


def _paths(config):
    if config is None:
        return []
    if isinstance(config, (str, bytes, os.PathLike)):
        return [os.fsdecode(config)]
    return [os.fsdecode(c) for c in config]


def _cycle(c):
    """A cycle's name or path as the command line takes it (a path object, bytes)."""
    if c is None:
        raise TypeError("cycle: give a cycle's name (cabin.cycles()) or a file's path, not None")
    if isinstance(c, (bytes, os.PathLike)):
        return os.fsdecode(c)
    return str(c)


def play(cycle="lap", config=None, set=None, climate=None, rate=1.0, repeat=1,
         cycles_dir="cycles"):
    """Run a drive cycle as ``cabin play`` does.

    cycle: a shipped cycle's name (``cabin.cycles()``) or a path to a cycle file;
    config: a config.toml path (or a list of them, later ones win); set: keys over it,
    ``{"ambient.t_c": 35}`` (or ``["ambient.t_c=35"]``); climate: a ``[climates]`` preset;
    rate: trace rows per simulated second; repeat: drive the cycle this many times back to
    back; cycles_dir: the folder of user cycles (``cycles``, as the command line).

    Returns (trace, summary): the trace's columns as ``cabin play --out`` writes them, one row
    per output instant, and the summary as ``--summary`` writes it.
    """
    if isinstance(rate, (bool, np_bool)):
        raise ValueError(f"rate={rate!r}: give a number of rows per simulated second")
    names, columns, summary, whole, said = _call(
        _native.play, _cycle(cycle), _paths(config), climate, _sets(set), os.fspath(cycles_dir),
        float(rate), _whole("repeat", repeat, 1))
    _warn(said)
    # The columns the CSV writes as whole numbers (the gear, the 0/1 flags) are integers.
    trace = pl.DataFrame(dict(zip(names, columns))).with_columns(
        [pl.col(c).cast(pl.Int64) for c in whole])
    return trace, json.loads(summary)


def sweep(cycle="lap", grid=None, config=None, set=None, climate=None, jobs=None,
          cycles_dir="cycles"):
    """Run a grid as ``cabin sweep`` does: one row per run.

    cycle: a name or a list of them; grid: ``{"ambient.t_c": [20, 30, 40],
    "vehicle.powertrain": ["ice", "ev"]}`` (every combination; None: one run); config and
    set: as ``play``'s, for every run; climate: a preset name or a list of them; jobs: worker
    threads (None: every core); cycles_dir: the folder of user cycles. The columns: run,
    cycle, climate, one per grid key, then the summary's.
    """
    if cycle is None:
        _cycle(cycle)
    cycles_ = [cycle] if isinstance(cycle, (str, bytes, os.PathLike)) else list(cycle)
    climates = [] if climate is None else [climate] if isinstance(climate, str) else list(climate)
    if grid is not None and not hasattr(grid, "items"):
        raise TypeError(f"grid: give a dict of keys to their values, not {type(grid).__name__}")
    grid = {} if grid is None else grid
    axes = [(k, [_value(v) for v in _values(vs)]) for k, vs in grid.items()]
    if jobs is not None:
        every = " (or None for every core)"
        jobs = _whole("jobs", jobs, 1, " of worker threads" + every, " worker thread" + every)
    rows, fields, said = _call(_native.sweep, [_cycle(c) for c in cycles_], climates,
                               _paths(config), _sets(set), axes, os.fspath(cycles_dir),
                               jobs or os.cpu_count() or 1)
    _warn(said)
    records = []
    for run, cyc, clim, values, summary in rows:
        r = {"run": run, "cycle": cyc, "climate": clim}
        r.update({k: _typed(v) for (k, _), v in zip(axes, values)})
        r.update(json.loads(summary))
        records.append(r)
    df = pl.DataFrame(records, infer_schema_length=None)
    # The same columns whatever ran (the CLI's): an ICE-only grid has the EV columns, null,
    # and `climate` is text even when no run has one.
    missing = [f for f in fields if f not in df.columns]
    df = df.with_columns([pl.lit(None, dtype=pl.Float64).alias(f) for f in missing])
    df = df.with_columns(pl.col("climate").cast(pl.String))
    head = ["run", "cycle", "climate"] + [k for k, _ in axes]
    order = head + [f for f in fields if f not in head]
    return df.select(order + [c for c in df.columns if c not in order])


def _values(vs):
    """A grid dimension's values: a list (or any iterable: a numpy array) of them, or one
    value on its own. A string is one value, not its characters ({"ambient.t_c": "30"} is
    30 °C, not 3 and 0); so is a number, numpy's scalars included."""
    if isinstance(vs, (str, bytes, bool, np_bool, numbers.Number, os.PathLike)):
        return [vs]
    if getattr(vs, "ndim", None) == 0:  # a 0-d numpy array: one value
        return [vs.item()]
    return list(vs)


def _typed(v):
    """A grid value as the sweep's CSV reads back: a number when it is one, a bool for
    true and false (as `set` takes them)."""
    if v in ("true", "false"):
        return v == "true"
    try:
        return float(v)
    except ValueError:
        return v


def keys(prefix=None):
    """Every settable key (those starting with ``prefix``): key, unit, default, what it
    allows, its range with the defaults (min, max), and config.toml's note."""
    rows = [k for k in _native.keys() if prefix is None or k[0].startswith(prefix)]
    if prefix is not None and not rows:
        # A typo: the command line's refusal, with the sections keys() lists. The presets
        # and the workbench's bindings are not keys set by value: the command line lists
        # them.
        refusal = _native.keys_refusal(str(prefix))
        if refusal:
            sections = sorted({k[0].split(".")[0] for k in _native.keys()})
            head = refusal.split(" (the sections: ")[0]
            raise ValueError(f"{head} (the sections: {', '.join(sections)})")
        raise ValueError(f"keys({prefix!r}): no settable key starts with `{prefix}` (the "
                         f"presets and the workbench's keys are not set by value); "
                         f"`cabin keys {prefix}` lists what it names")
    return pl.DataFrame(
        {
            "key": [k[0] for k in rows],
            "unit": [k[1] for k in rows],
            "default": [k[2] for k in rows],
            "allowed": [k[3] for k in rows],
            "min": [None if k[4] is None else k[4][0] for k in rows],
            "max": [None if k[4] is None else k[4][1] for k in rows],
            "note": [k[5] for k in rows],
        },
        schema={"key": pl.String, "unit": pl.String, "default": pl.String,
                "allowed": pl.String, "min": pl.Float64, "max": pl.Float64,
                "note": pl.String},
    )


def cycles(cycles_dir="cycles"):
    """The drive cycles, shipped and in ``cycles_dir``, with their statistics; a file there
    that does not read is a CabinWarning naming it, as ``cabin cycles`` warns of it."""
    listed, bad = _native.cycles(os.fspath(cycles_dir))
    _warn(bad, stacklevel=3)
    return pl.DataFrame(json.loads(listed))
