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

__all__ = ["fit", "read_table", "simulate", "Table", "OBSERVABLES"]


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
        relative_error=0.0, threads=0):
    """Fit phi_J, the critical exponents and the amplitudes by data collapse,
    as ``jamscale fit`` does (docs/fitting.md).

    phi, gdot, value, error: one value per state point (array-like). For a
    joint fit (``observable="all"``, one phi_J shared by T, S, P and omega),
    value and error are dicts keyed by observable. Without error bars, give
    ``relative_error``.

    mode: "free", "mean-field" or "hatano"; fix: {"phi_J": 0.84285, ...};
    knots: 0 chooses the master curve's knots by AICc; corrections: "auto",
    "on" or "off" (leading correction to scaling); threads: 0 uses all cores.

    Returns a dict with the fields of ``jamscale fit --json``: phi_J and every
    fitted parameter as {"value", "err", "err_cov", "err_boot", "err_sys",
    ...}, chi2, chi2_per_dof, aic, identifiable, notes, predictions
    (z-scores against the mean-field and Hatano exponents), ...
    """
    columns = {"phi": phi, "gdot": gdot}
    order = ["phi", "gdot"]
    if isinstance(value, Mapping):
        for name, v in value.items():
            columns[name] = v
            order.append(name)
            if error is not None:
                if not isinstance(error, Mapping) or name not in error:
                    raise ValueError(f"jamscale.fit: error must be a dict with the keys of value (no {name!r})")
                columns[name + "_err"] = error[name]
                order.append(name + "_err")
    else:
        if observable == "all":
            raise ValueError("jamscale.fit: observable all needs value (and error) as dicts {observable: values}")
        columns[observable] = value
        order.append(observable)
        if error is not None:
            columns[observable + "_err"] = error
            order.append(observable + "_err")
    text = _jamscale.fit(columns, order, observable, mode, float(delta), dict(fix or {}), float(gdot_min),
                         float(gdot_max), float(dphi_max), int(bootstrap), int(knots), corrections,
                         bool(window_test), bool(scan), bool(shared_alpha), float(relative_error), int(threads))
    return json.loads(text)


def simulate(*, phi, gdot, dim=2, n=500, strain=10.0, discard_strain=1.0, target_error=0.0,
             target_observable="S", seed=1, sample_every=0, dt=None, dispersion="poly", law="power",
             damping="linear", delta=1.0, k=1.0, eta=1.0, epsilon=1.0, skin=0.3, threads=1):
    """Shear one state point (phi, gdot) under Lees-Edwards boundaries, as
    ``jamscale simulate`` does, with the same defaults (``jamscale simulate
    --help`` explains each).

    Returns a dict with the fields of ``jamscale simulate --json``: T, S, P,
    omega and Z (and the contact and kinetic parts) as {"value", "err"} with
    one standard error, the inputs, the strain run and the provenance. The GIL
    is released while the simulation runs.
    """
    if int(seed) < 0 or int(seed) >= 2**64:
        raise ValueError(f"--seed {seed}: accepted range 0 to 18446744073709551615")
    text = _jamscale.simulate(int(dim), float(phi), float(gdot), int(n), float(strain), float(discard_strain),
                              float(target_error), target_observable, int(seed), int(sample_every),
                              None if dt is None else float(dt), dispersion, law, damping, float(delta),
                              float(k), float(eta), float(epsilon), float(skin), int(threads))
    return json.loads(text)
