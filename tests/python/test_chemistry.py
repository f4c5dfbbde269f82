"""Speciation and titration: vectorised, equal to `pmbc speciate` and `pmbc titrate`."""
import numpy as np
import pytest

import pmbc
from conftest import read_csv_columns


def test_scalar_and_array_agree():
    one = pmbc.speciate(0.05, 0.0055, 0.005, 0.02, 5000.0, 298.0)
    many = pmbc.speciate(np.full(4, 0.05), 0.0055, 0.005, [0.0, 0.01, 0.02, 0.03])
    assert isinstance(one["ph"], float)
    assert many["ph"].shape == (4,)
    assert many["ph"][2] == one["ph"]
    assert many["converged"].all()


def test_broadcasting_keeps_the_shape():
    base = np.linspace(0.0, 0.1, 12).reshape(3, 4)
    s = pmbc.speciate(0.05, 0.0055, 0.005, base, temperature=[[298.0], [300.0], [310.0]])
    assert s["ph"].shape == (3, 4)
    assert s["ph"][1, 2] == pmbc.speciate(0.05, 0.0055, 0.005, float(base[1, 2]), 5000.0, 300.0)["ph"]


def test_a_million_compositions_in_one_call():
    base = np.linspace(0.0, 0.1, 1_000_000)
    s = pmbc.speciate(0.05, 0.0055, 0.005, base)
    assert s["ph"].shape == (1_000_000,)
    assert s["converged"].all()
    assert np.all(np.diff(s["ph"]) > 0)  # more base, higher pH


def test_errors_are_input_errors_with_the_cli_message():
    with pytest.raises(pmbc.InputError, match=r"base\[1\]: \"-1\" is negative; concentrations must be >= 0 mol/L"):
        pmbc.speciate(0.05, 0.0055, 0.005, [0.0, -1.0])
    with pytest.raises(ValueError, match="outside 273-333 K"):
        pmbc.speciate(0.05, 0.0055, 0.005, 0.0, 5000.0, 400.0)
    assert pmbc.speciate(0.05, 0.0055, 0.005, 0.0, 5000.0, 400.0, allow_extrapolation=True)["converged"]


@pytest.mark.parametrize("solver", ["robust", "thesis"])
def test_speciate_equals_the_command_line(tmp_path, pmbc_cli, solver):
    rng = np.random.default_rng(5)
    n = 200
    cols = {
        # Around the thesis's wastewaters, where the thesis's Newton converges too.
        "weak_acid": rng.uniform(0.03, 0.06, n), "strong_acid": rng.uniform(0.004, 0.01, n),
        "salt": rng.uniform(0.0, 0.005, n), "base": rng.uniform(0.0, 0.04, n),
        "dg": rng.uniform(5000, 7000, n), "temperature": rng.uniform(290, 310, n),
    }
    if solver == "thesis":  # a smooth sequence: its Newton is warm-started row to row
        cols["base"] = np.linspace(0.0, 0.03, n)
        cols["dg"] = np.full(n, 5000.0)
        cols["temperature"] = np.full(n, 298.0)
    with open(tmp_path / "in.csv", "w") as f:
        f.write(",".join(cols) + "\n")
        for i in range(n):
            f.write(",".join(repr(float(cols[c][i])) for c in cols) + "\n")
    pmbc_cli("speciate", "--in", tmp_path / "in.csv", "--out", tmp_path / "out.csv", "--solver", solver)
    cli = read_csv_columns(tmp_path / "out.csv")
    py = pmbc.speciate(*cols.values(), solver=solver)
    for name in ("ph", "x", "delta", "iterations"):
        np.testing.assert_array_equal(py[name], cli[name], err_msg=name)


def test_titrate_equals_the_command_line(tmp_path, pmbc_cli):
    pmbc_cli("titrate", "--points", 301, "--base-max", 0.08, "--out", tmp_path / "t.csv")
    cli = read_csv_columns(tmp_path / "t.csv")
    py = pmbc.titrate(points=301, base_max=0.08)
    for name in ("base_mol_per_l", "ph", "gain"):
        np.testing.assert_array_equal(py[name], cli[name], err_msg=name)


def test_constants_are_vectorised():
    kw = pmbc.water_ion_product(np.array([298.0, 310.0]))
    assert kw.shape == (2,) and 0.9e-14 < kw[0] < 1.2e-14
    assert pmbc.dissociation_constant(5000.0, 298.0) == pytest.approx(np.exp(-5000.0 / (1.987 * 298.0)))
