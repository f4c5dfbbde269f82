"""The estimators on arrays, a study into a results db (equal to `pmbc batch`'s), the statistics."""
import numpy as np
import pytest

import pmbc

STUDY = """
[study]
name = "python-small"
base = "regulatory"
seeds = [747, 137]
measures = ["iae", "base_used_l"]

[set]
run.engine = "exact"
run.duration_s = 400.0

[[axis]]
key = "split.fixed"
values = [0.6, 0.7]
"""


def test_adapt_par_on_a_runs_readings_gives_the_controllers_estimates():
    c = pmbc.run("step").columns
    i = np.nonzero(c["adapted"])[0][:20]
    i = i[np.diff(np.r_[i[0] - 5, i]) == 5]  # consecutive control instants: chained starts
    ph = np.stack([c["ph_in_filt"], c["ph_mid_filt"], c["ph_out_filt"]], -1)[i]
    base = np.stack([np.zeros_like(c["e_mid_est"]), c["e_mid_est"], c["e_out_est"]], -1)[i]
    a = pmbc.adapt_par(ph, base, influent_temperature=c["t_in_k"][i],
                       effluent_temperature=c["t_out_k"][i], wastewater_flow=c["af_filt_lpm"][i],
                       base_flow=c["bf_filt_lpm"][i], split=c["split"][i - 1],
                       start=(c["af_fict"][i[0] - 1], c["dg_fict"][i[0] - 1]), chain=True)
    np.testing.assert_array_equal(a["af"], c["af_fict"][i])
    np.testing.assert_array_equal(a["dgf"], c["dg_fict"][i])
    assert a["covariance"].shape == (len(i), 2, 2)


def test_ceres_estimate_recovers_an_acid_with_its_covariance():
    base = np.linspace(0.0, 0.05, 15)
    dilution = 1.0 - base / 0.1
    true_af, true_dgf = 0.05, 6000.0
    # The fictitious acid's pH at each reading: a weak acid Af*dilution at dGf, no salt.
    ph = pmbc.speciate(true_af * dilution, 0.0, 0.0, base, true_dgf, 298.0)["ph"]
    fit = pmbc.estimate(ph, base, 298.0, dilution)
    assert fit["usable"]
    assert fit["af"] == pytest.approx(true_af, rel=1e-6)
    assert fit["dgf"] == pytest.approx(true_dgf, rel=1e-6)
    assert fit["covariance"].shape == (2, 2)
    with pytest.raises(pmbc.InputError, match="residual"):
        pmbc.estimate(ph, base, residual="nope")


def test_study_equals_pmbc_batch(tmp_path, pmbc_cli):
    study = tmp_path / "small.toml"
    study.write_text(STUDY)
    pmbc_cli("batch", study, "--db", tmp_path / "cli.sqlite", "--jobs", 2)
    ours = pmbc.run_study(study, db=tmp_path / "py.sqlite", jobs=2)
    assert ours.dump() == pmbc.read_results(tmp_path / "cli.sqlite").dump()
    cols = ours.columns
    assert list(cols["split.fixed"]) == ["0.6", "0.6", "0.7", "0.7"]
    assert (cols["status"] == "ok").all()
    # A case's measure is its run's summary.
    r = pmbc.run("regulatory", engine="exact", duration_s=400.0, fixed=0.7, seed=137)
    assert cols["iae"][3] == r.summary["iae"]
    # Resuming runs nothing more; a db in memory works too.
    assert pmbc.run_study(study, db=tmp_path / "py.sqlite").dump() == ours.dump()
    assert pmbc.run_study(study).dump() == ours.dump()


def test_describe_is_the_reports_statistics():
    s = pmbc.describe([1.0, 2.0, 3.0, 4.0])
    assert s["n"] == 4 and s["mean"] == 2.5
    assert s["half_width"] == pytest.approx(pmbc.student_t_quantile(0.975, 3) * s["sd"] / 2.0)
    assert pmbc.student_t_quantile(0.975, 3) == pytest.approx(3.182446305284263)
