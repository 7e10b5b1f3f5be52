"""The Python module against the jamscale command: same numbers to the last
digit, same one-line errors (run by scripts/test after ctest, with
PYTHONPATH=build/python and JAMSCALE_BINARY=build/jamscale)."""

import csv
import json
import os
import pathlib
import re
import subprocess
import threading

import numpy as np
import pytest

import jamscale

ROOT = pathlib.Path(__file__).resolve().parents[2]
BINARY = os.environ.get("JAMSCALE_BINARY", str(ROOT / "build" / "jamscale"))
TABLE = ROOT / "data" / "tables" / "poly2d_delta1_n1000"


def cli(*args, check=True):
    return subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True, check=check)


def cli_error(*args):
    """The command's one-line error, without its 'jamscale: error: ' prefix."""
    p = cli(*args, check=False)
    assert p.returncode != 0, p.stderr
    line = p.stderr.strip().splitlines()[-1]
    return re.sub(r" \(see jamscale --help\)$", "", re.sub(r"^jamscale: error: ", "", line))


def without_run_facts(j):
    """Where and when it ran, and who called: the only fields allowed to differ."""
    return {k: v for k, v in j.items() if k not in ("provenance", "table", "wall_seconds",
                                                     "production_wall_seconds", "particle_steps_per_second")}


def test_read_table_equals_the_csv_text():
    t = jamscale.read_table(TABLE / "table.h5", frame=False)
    with open(TABLE / "table.csv") as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    header, body = rows[0], rows[1:]
    assert list(t.keys()) == header
    for c, name in enumerate(header):
        np.testing.assert_array_equal(t[name], np.array([float(r[c]) for r in body]))
    assert t.metadata["scene"] == "poly2d_delta1_n1000"
    assert t["S"].dtype == np.float64 and len(t["S"]) == len(body)


def test_read_table_of_a_directory_is_its_table():
    a = jamscale.read_table(TABLE, frame=False)
    b = jamscale.read_table(TABLE / "table.csv", frame=False)
    for name in a:
        np.testing.assert_array_equal(a[name], b[name])


def test_read_table_as_data_frame_where_pandas_is():
    pandas = pytest.importorskip("pandas")
    df = jamscale.read_table(TABLE)
    assert isinstance(df, pandas.DataFrame)
    assert df.attrs["scene"] == "poly2d_delta1_n1000"


def test_fit_equals_the_command_to_the_last_digit(tmp_path):
    args = ["--observable", "S", "--gdot-min", "1e-5", "--bootstrap", "20", "--threads", "2"]
    cli("fit", TABLE / "table.h5", *args, "--json", tmp_path / "fit.json")
    from_cli = json.loads((tmp_path / "fit.json").read_text())
    t = jamscale.read_table(TABLE / "table.h5", frame=False)
    from_python = jamscale.fit(t["phi"], t["gdot"], t["S"], t["S_err"], observable="S", gdot_min=1e-5,
                               bootstrap=20, threads=2)
    assert without_run_facts(from_python) == without_run_facts(from_cli)
    # And it is a fit: phi_J near the seed's 0.84285, with every error part.
    phi_J = from_python["phi_J"]
    assert abs(phi_J["value"] - 0.8428) < 0.01
    assert {"err", "err_cov", "err_boot", "err_sys"} <= phi_J.keys()
    assert from_python["provenance"]["command_line"] == "python3: jamscale.fit"


def test_fit_of_a_mean_field_table_recovers_its_phi_J():
    # Exact mean-field scaling for S at Delta = 1 (Eq. (exponents): y_phi = 1, y_gamma = 2/5) with a
    # smooth scaling function, S = |Phi|^y_phi F(gdot / |Phi|^(y_phi / y_gamma)), phi_J = 0.842.
    phi_J, y_phi, y_gamma = 0.842, 1.0, 0.4
    phi, gdot = np.meshgrid(np.linspace(0.83, 0.855, 6), np.logspace(-6, -3, 7))
    phi, gdot = phi.ravel(), gdot.ravel()
    dphi = phi - phi_J
    x = gdot / np.abs(dphi) ** (y_phi / y_gamma)
    # F interpolates the asymptotes: jammed, S -> |Phi| (yield stress); unjammed, S ~ gdot^2 (Bagnold).
    jammed = dphi > 0
    f = np.where(jammed, (1 + x ** y_gamma), x ** 2 / (1 + x ** (2 - y_gamma)))
    s = np.abs(dphi) ** y_phi * f
    r = jamscale.fit(phi, gdot, s, relative_error=0.005, bootstrap=0, corrections="off", threads=1)
    assert r["identifiable"]
    assert abs(r["phi_J"]["value"] - phi_J) < 3 * r["phi_J"]["err"]
    assert abs(r["y_gamma"]["value"] - y_gamma) < 3 * r["y_gamma"]["err"]
    assert abs(r["y_phi"]["value"] - y_phi) < 3 * r["y_phi"]["err"]


def test_simulate_equals_the_command(tmp_path):
    point = dict(phi=0.80, gdot=1e-2, n=64, strain=0.5, discard_strain=0.1, seed=7)
    cli("simulate", *sum(([f"--{k.replace('_', '-')}", v] for k, v in point.items()), []), "--json",
        tmp_path / "sim.json", "--quiet")
    from_cli = json.loads((tmp_path / "sim.json").read_text())
    from_python = jamscale.simulate(**point)
    for name in ("T", "S", "P", "omega", "Z"):
        assert from_python[name] == from_cli[name], name
        assert from_python[name]["err"] > 0
    assert without_run_facts(from_python) == without_run_facts(from_cli)


# Every argument away from its default, valid and quick (as tests/params_schema_test.cc's point).
EVERY_ARGUMENT = dict(phi=0.8, gdot=1e-2, dim=2, dispersion="bi", law="power", delta=1.5, damping="hertz", k=2.0,
                      eta=0.5, epsilon=3.0, n=256, dt=0.05, strain=2.0, discard_strain=0.5, target_error=0.5,
                      target_observable="P", seed=9, sample_every=20, skin=0.25, threads=2)


def test_simulate_takes_every_argument_of_the_schema_and_records_each():
    """The arguments come from the state point's parameter schema: this test must list every one (a field added
    to the schema fails it until it is here), and each reaches the run's recorded inputs."""
    arguments = jamscale.simulate_arguments()
    assert set(arguments) == set(EVERY_ARGUMENT)
    for name, a in arguments.items():
        assert a["kind"] in ("number", "integer", "text") and a["help"], name
        assert name in jamscale.simulate.__doc__, name
    inputs = jamscale.simulate(**EVERY_ARGUMENT)["inputs"]
    for name, value in EVERY_ARGUMENT.items():
        assert inputs[name] == value, name


def test_simulate_defaults_are_the_commands():
    """The defaults simulate_arguments reports are those the command's --help shows."""
    help_text = cli("simulate", "--help").stdout
    for name, a in jamscale.simulate_arguments().items():
        option = "--" + name.replace("_", "-")
        line = next(ln for ln in help_text.splitlines() if ln.strip().startswith(option + " "))
        if a["default"] is None:
            assert "=" not in line.split()[1], line
        else:
            assert f"={a['default']:g} " in line if a["kind"] == "number" else f"={a['default']} " in line, line


def test_simulate_refuses_an_argument_it_does_not_know():
    with pytest.raises(ValueError, match=r"jamscale.simulate: no argument strian \(accepted: dim, dispersion"):
        jamscale.simulate(phi=0.84, gdot=1e-3, strian=3)
    with pytest.raises(ValueError, match=r"no argument gr_r_max"):
        jamscale.simulate(phi=0.84, gdot=1e-3, gr_r_max=3)


def test_simulate_releases_the_gil():
    """While simulate runs, this thread keeps running: the longest pause between two of its loops is a small
    part of the run. With the GIL held, the pause would last the whole run."""
    import time
    done = threading.Event()
    result = {}

    def run():
        result["S"] = jamscale.simulate(phi=0.80, gdot=1e-3, n=2000, strain=3.0, discard_strain=0.1)["S"]
        done.set()

    worker = threading.Thread(target=run)
    start = last = time.perf_counter()
    longest = 0.0
    worker.start()
    while not done.is_set():
        now = time.perf_counter()
        longest = max(longest, now - last)
        last = now
    worker.join()
    duration = time.perf_counter() - start
    assert result["S"]["value"] > 0
    assert duration > 0.2, "the run is too short to tell"
    assert longest < duration / 4, (longest, duration)


@pytest.mark.parametrize("python_call, cli_args", [
    (lambda: jamscale.simulate(phi=1.5, gdot=1e-3), ["simulate", "--phi", "1.5"]),
    (lambda: jamscale.simulate(phi=0.84, gdot=-1.0), ["simulate", "--gdot", "-1"]),
    (lambda: jamscale.simulate(phi=0.84, gdot=1e-3, dim=7), ["simulate", "--dim", "7"]),
    (lambda: jamscale.simulate(phi=0.84, gdot=1e-3, law="hooke"), ["simulate", "--law", "hooke"]),
    (lambda: jamscale.fit([0.84], [1e-3], [1.0], [0.1], mode="bogus"),
     ["fit", TABLE / "table.csv", "--mode", "bogus"]),
    (lambda: jamscale.fit([0.84], [1e-3], [1.0], [0.1], knots=2), ["fit", TABLE / "table.csv", "--knots", "2"]),
    (lambda: jamscale.fit([0.84], [1e-3], [1.0], [0.1], search=9), ["fit", TABLE / "table.csv", "--search", "9"]),
    (lambda: jamscale.fit([0.84], [1e-3], [1.0], [0.1], observable="Q"),
     ["fit", TABLE / "table.csv", "--observable", "Q"]),
    (lambda: jamscale.fit([0.84], [1e-3], [1.0], [0.1], threads=-1), ["fit", TABLE / "table.csv", "--threads", "-1"]),
    (lambda: jamscale.simulate(phi=0.84, gdot=1e-3, seed=-3), ["simulate", "--seed", "-3"]),
    (lambda: jamscale.simulate(phi=0.84, gdot=1e-3, threads=0), ["simulate", "--threads", "0"]),
])
def test_bad_arguments_raise_the_commands_message(python_call, cli_args):
    with pytest.raises(ValueError) as e:
        python_call()
    assert str(e.value) == cli_error(*cli_args)
    assert "\n" not in str(e.value)


def test_bad_data_raise_value_error_naming_the_row():
    with pytest.raises(ValueError, match=r"jamscale.fit: row 2: S = -1 must be > 0"):
        jamscale.fit([0.84, 0.85], [1e-3, 1e-3], [1.0, -1.0], [0.1, 0.1])
    with pytest.raises(ValueError, match=r"gdot has 1 values, phi has 2"):
        jamscale.fit([0.84, 0.85], [1e-3], [1.0, 2.0], [0.1, 0.1])
    with pytest.raises(ValueError, match=r"no column 'S_err'"):
        jamscale.fit([0.84, 0.85], [1e-3, 1e-3], [1.0, 2.0])
    with pytest.raises(ValueError, match=r"nowhere.h5"):
        jamscale.read_table("/nowhere.h5")


@pytest.mark.parametrize("call, message", [
    (lambda: jamscale.fit(["a", "b"], [1e-3, 1e-3], [1.0, 2.0], [0.1, 0.1]), r"jamscale.fit: phi: not an array"),
    (lambda: jamscale.fit([[0.84]], [1e-3], [1.0], [0.1]), r"phi: one value per state point"),
    (lambda: jamscale.fit([0.84], [1e-3], [1.0], {"S": [0.1]}), r"error is a dict but value is not"),
    (lambda: jamscale.fit([0.84], [1e-3], [1.0], [0.1], window_test="False"), r"--window-test 'False'"),
    (lambda: jamscale.fit([0.84], [1e-3], [1.0], [0.1], threads=2**40), r"--threads 1099511627776"),
    (lambda: jamscale.simulate(phi=0.84, gdot=1e-3, dim=2.7), r"--dim 2.7: accepted range an integer"),
    (lambda: jamscale.simulate(phi="dense", gdot=1e-3), r"--phi 'dense': accepted range a number"),
])
def test_arguments_of_the_wrong_type_raise_one_line(call, message):
    with pytest.raises(ValueError, match=message) as e:
        call()
    assert "\n" not in str(e.value)


def test_the_notebook_example_in_docs_runs(tmp_path):
    """docs/python.md's example, on a CSV of the user's own (here: S of the shipped table, no comments)."""
    text = (ROOT / "docs" / "python.md").read_text()
    example = re.search(r"```python\n(.*?)```", text, re.S).group(1)
    t = jamscale.read_table(TABLE / "table.h5", frame=False)
    keep = t["gdot"] >= 1e-5
    np.savetxt(tmp_path / "my_table.csv", np.column_stack([t[c][keep] for c in ("phi", "gdot", "S", "S_err")]),
               delimiter=",", header="phi,gdot,S,S_err", comments="", fmt="%.17g")
    (tmp_path / "example.py").write_text(example)
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=str(pathlib.Path(jamscale.__file__).resolve().parents[1]))
    p = subprocess.run(["/usr/bin/python3", "example.py"], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    # phi_J near 0.840 (0.83998 +- 0.00048 with the knot scan's wider search, 0.84016 without), to a few 1e-4
    assert re.search(r"phi_J = 0\.8(39|40)\d+ \+- 0\.000\d+", p.stdout), p.stdout
    assert (tmp_path / "collapse.png").stat().st_size > 10000
