"""jamscale from Python: collapse fits of your own arrays, the tables that
``jamscale generate`` writes, and single state points of the sheared soft-sphere
simulator, computed by the same C++ code as the ``jamscale`` command, without
files or subprocesses (docs/python.md).

Units are the command's: particle mass m = 1, largest diameter sigma_0 = 1,
spring constant k = 1; time in sqrt(m sigma_0^(1-Delta) / k).

Bad arguments raise ValueError with the command's one-line message, which
names the option as the command line spells it (``--phi 1.5: accepted range
0 < phi < 1``).
"""

import json
import math
from collections.abc import Mapping

from . import _jamscale

__version__ = _jamscale.__version__
git_commit = _jamscale.git_commit

OBSERVABLES = ("T", "S", "P", "omega")

__all__ = ["fit", "read_table", "simulate", "simulate_arguments", "Table", "OBSERVABLES"]


# Arguments are checked here as strictly as the command line checks its
# options: 2.7 is not an integer and "False" is not a boolean. Each failure
# is one line naming the argument, as a ValueError.
def _array(name, x):
    import numpy
    try:
        a = numpy.asarray(x, dtype=float)
    except (TypeError, ValueError) as e:
        raise ValueError(f"jamscale.fit: {name}: not an array of numbers ({e})") from None
    if a.ndim != 1:
        raise ValueError(f"jamscale.fit: {name}: one value per state point (got an array of shape {a.shape})")
    return a


def _int(option, x, lo=-2**31, hi=2**31 - 1):
    """An integer the C++ side can hold; its own range is checked there, in the command's words."""
    import numbers
    if isinstance(x, bool) or not isinstance(x, numbers.Integral):
        raise ValueError(f"{option} {x!r}: accepted range an integer")
    if not lo <= int(x) <= hi:
        raise ValueError(f"{option} {x}: accepted range {lo} to {hi}")
    return int(x)


def _real(option, x):
    import numbers
    if isinstance(x, bool) or not isinstance(x, numbers.Real):
        raise ValueError(f"{option} {x!r}: accepted range a number")
    return float(x)


def _bool(option, x):
    import numpy
    if not isinstance(x, (bool, numpy.bool_)):
        raise ValueError(f"{option} {x!r}: accepted range True or False")
    return bool(x)


def _str(option, x):
    if not isinstance(x, str):
        raise ValueError(f"{option} {x!r}: accepted range a string")
    return x


class Table(dict):
    """A table's columns by name (numpy arrays of float64), in file order.

    ``metadata`` holds the table's key/value strings: provenance, delta, ...
    """

    def __init__(self, columns, metadata):
        super().__init__(columns)
        self.metadata = dict(metadata)


def read_table(path, frame=None):
    """Read a table: HDF5 or CSV as ``jamscale generate`` writes it, or a scan
    directory (its table.h5, else table.csv).

    Returns a pandas DataFrame (metadata in ``.attrs``) where pandas is
    installed, else a :class:`Table` (a dict of numpy arrays with
    ``.metadata``). ``frame=True`` or ``False`` chooses explicitly.
    """
    columns, metadata = _jamscale.read_table(str(path))
    if frame is None:
        try:
            import pandas  # noqa: F401
            frame = True
        except ImportError:
            frame = False
    if frame:
        import pandas
        df = pandas.DataFrame(columns)
        df.attrs.update(metadata)
        return df
    return Table(columns, metadata)


def fit(phi, gdot, value, error=None, observable="S", mode="free", delta=1.0, fix=None,
        gdot_min=0.0, gdot_max=math.inf, dphi_max=math.inf, bootstrap=200, knots=0,
        corrections="auto", window_test=False, scan=False, shared_alpha=False,
        relative_error=0.0, threads=0, search=2):
    """Fit phi_J, the critical exponents and the amplitudes by data collapse,
    as ``jamscale fit`` does (docs/fitting.md).

    phi, gdot, value, error: one value per state point (array-like). For a
    joint fit (``observable="all"``, one phi_J shared by T, S, P and omega,
    or a comma list such as ``"T,S,P"``), value and error are dicts keyed by
    observable. Without error bars, give
    ``relative_error``.

    delta: Delta of the contact law, which the mean-field and Hatano exponents
    depend on. The command reads it from a table's metadata; here give it:
    ``delta=float(t.metadata["delta"])`` for a table t of ``read_table``.

    mode: "free", "mean-field" or "hatano"; fix: {"phi_J": 0.84285, ...};
    knots: 0 chooses the master curve's knots by AICc; search: with knots=0,
    how many of the multi-start's next-best optima that choice also starts
    from (0 to 8); corrections: "auto",
    "on" or "off" (leading correction to scaling); threads: 0 uses all cores.

    Returns a dict with the fields of ``jamscale fit --json``: phi_J and every
    fitted parameter as {"value", "err", "err_cov", "err_boot", "err_sys",
    "err_model", ...}, chi2, chi2_per_dof, aic, identifiable, notes, predictions
    (z-scores against the mean-field and Hatano exponents), ...
    """
    columns = {"phi": _array("phi", phi), "gdot": _array("gdot", gdot)}
    order = ["phi", "gdot"]
    observable = _str("--observable", observable)
    if isinstance(value, Mapping):
        if error is not None and not isinstance(error, Mapping):
            raise ValueError("jamscale.fit: value is a dict of observables, so error must be one too")
        for name, v in value.items():
            columns[name] = _array(name, v)
            order.append(name)
            if error is not None:
                if name not in error:
                    raise ValueError(f"jamscale.fit: error must be a dict with the keys of value (no {name!r})")
                columns[name + "_err"] = _array(name + "_err", error[name])
                order.append(name + "_err")
    else:
        if observable == "all" or "," in observable:
            raise ValueError(f"jamscale.fit: observable {observable} (a joint fit) needs value (and error) as dicts "
                             "{observable: values}")
        if isinstance(error, Mapping):
            raise ValueError("jamscale.fit: error is a dict but value is not")
        columns[observable] = _array(observable, value)
        order.append(observable)
        if error is not None:
            columns[observable + "_err"] = _array(observable + "_err", error)
            order.append(observable + "_err")
    fixed = {}
    for k, v in dict(fix or {}).items():
        fixed[_str("--fix", k)] = _real(f"--fix {k}=", v)
    text = _jamscale.fit(columns, order, observable, _str("--mode", mode), _real("--delta", delta), fixed,
                         _real("--gdot-min", gdot_min), _real("--gdot-max", gdot_max), _real("--dphi-max", dphi_max),
                         _int("--bootstrap", bootstrap), _int("--knots", knots), _int("--search", search),
                         _str("--corrections", corrections), _bool("--window-test", window_test),
                         _bool("--scan", scan), _bool("--shared-alpha", shared_alpha),
                         _real("--relative-error", relative_error), _int("--threads", threads))
    return json.loads(text)


def simulate_arguments():
    """The arguments of simulate, from the state point's parameter schema (the C++ side): for each its name, kind
    ("number", "integer" or "text"), unit, help and default (None for dt: the contact law's)."""
    return {a["name"]: a for a in _jamscale.simulate_arguments()}


def _as_text(option, kind, x):
    """x as the command line would spell it, checked for its kind (the C++ side checks the range)."""
    import numbers
    if kind == "text":
        return _str(option, x)
    if kind == "integer":
        if isinstance(x, bool) or not isinstance(x, numbers.Integral):
            raise ValueError(f"{option} {x!r}: accepted range an integer")
        return str(int(x))
    return repr(_real(option, x))


def simulate(*, phi, gdot, **options):
    """Shear one state point (phi, gdot) under Lees-Edwards boundaries, as
    ``jamscale simulate`` does, with the same arguments (by name, as the
    command's options: ``discard_strain`` for ``--discard-strain``) and the
    same defaults. The arguments are listed below, from the same parameter
    schema as the command's options.

    Returns a dict with the fields of ``jamscale simulate --json``: T, S, P,
    omega and Z (and the contact and kinetic parts) as {"value", "err"} with
    one standard error, the inputs, the strain run and the provenance. The GIL
    is released while the simulation runs.
    """
    arguments = simulate_arguments()
    given = dict(options, phi=phi, gdot=gdot)
    text = {}
    for name, x in given.items():
        if name not in arguments:
            raise ValueError(f"jamscale.simulate: no argument {name} (accepted: {', '.join(arguments)})")
        if name == "dt" and x is None:
            continue  # the law's default
        text[name] = _as_text("--" + name.replace("_", "-"), arguments[name]["kind"], x)
    return json.loads(_jamscale.simulate(text))


def _simulate_doc():
    lines = []
    for a in simulate_arguments().values():
        unit = f" [{a['unit']}]" if a["unit"] else ""
        default = "the law's" if a["default"] is None else repr(a["default"])
        lines.append(f"    {a['name']}{unit} (default {default}): {a['help']}")
    return "\n\n    Arguments:\n\n" + "\n".join(lines) + "\n"


simulate.__doc__ = (simulate.__doc__ or "") + _simulate_doc()  # None under python -OO
