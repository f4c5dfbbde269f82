"""Runs, recorded inputs and replays from Python: equal to `pmbc run` and `pmbc replay`."""
import threading

import numpy as np
import pytest

import pmbc
from conftest import read_csv_columns, read_json


@pytest.mark.parametrize("engine", ["thesis", "exact"])
def test_run_equals_the_command_line(tmp_path, pmbc_cli, engine):
    pmbc_cli("run", "--scenario", "step", "--engine", engine, "--seed", 137,
             "--out", tmp_path / "run.csv", "--summary", tmp_path / "s.json",
             "--record-inputs", tmp_path / "in.csv")
    cli = read_csv_columns(tmp_path / "run.csv")
    r = pmbc.run("step", engine=engine, seed=137, record_inputs=True)
    assert list(r.columns) == list(cli)
    for name, values in cli.items():
        np.testing.assert_array_equal(r[name], values, err_msg=name)
    assert r.summary == read_json(tmp_path / "s.json")
    assert r.inputs.csv == (tmp_path / "in.csv").read_text()


def test_scenario_file_dict_and_overrides(source_dir):
    path = source_dir / "scenarios" / "split-70-30.toml"
    from_file = pmbc.Scenario(path)
    assert from_file.settings()["split"]["fixed"] == 0.7
    as_dict = pmbc.Scenario({"influent": {"profile": "ramp"}, "split.fixed": 0.7}, run__engine="exact")
    assert as_dict.settings()["run"]["engine"] == "exact"
    assert as_dict.settings()["split"]["fixed"] == 0.7
    assert pmbc.Scenario("step", fixed=0.8).settings()["split"]["fixed"] == 0.8
    with pytest.raises(pmbc.InputError, match="ambiguous|no scenario key"):
        pmbc.Scenario("step", no_such_key=1)
    with pytest.raises(pmbc.InputError):
        pmbc.Scenario("no-such-scenario")


def test_engine_failure_carries_time_state_and_the_passes_before():
    with pytest.raises(pmbc.EngineFailure) as info:
        pmbc.run("step", newton_max_passes=1)
    e = info.value
    assert isinstance(e, RuntimeError)
    assert e.flag_name == "NEWTON_MAX_PASSES"
    assert e.time_s == pytest.approx(0.2)
    assert set(e.state) >= {"midpoint", "effluent", "ph"}
    assert e.result.summary["status"] == "failed"
    assert len(e.result["ph_out"]) == e.sample


def test_two_runs_in_two_threads_do_not_interfere():
    seeds = [747, 137]
    serial = [pmbc.run("regulatory", seed=s) for s in seeds]
    threaded = [None, None]

    def work(i):
        threaded[i] = pmbc.run("regulatory", seed=seeds[i])

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(serial, threaded):
        assert a.summary == b.summary
        for name in a.columns:
            np.testing.assert_array_equal(a[name], b[name])
    assert serial[0].summary["iae"] != serial[1].summary["iae"]


def test_replay_equals_the_command_line(tmp_path, pmbc_cli):
    r = pmbc.run("step", duration_s=300.0, record_inputs=True)
    r.inputs.save(tmp_path / "in.csv")
    pmbc_cli("replay", tmp_path / "in.csv", "--engine", "exact", "--out", tmp_path / "states.csv")
    cli = read_csv_columns(tmp_path / "states.csv")
    loaded = pmbc.RecordedInputs.load(str(tmp_path / "in.csv"))
    assert len(loaded) == len(r["time_s"])
    py = pmbc.replay(loaded, engine="exact")
    assert list(py.columns) == list(cli)
    for name, values in cli.items():
        np.testing.assert_array_equal(py[name], values, err_msg=name)
    # The thesis engine replays its own run: the true pH of every pass again.
    again = pmbc.replay(r.inputs, engine="thesis")
    np.testing.assert_array_equal(again["ph_out"], r["ph_out"])


def test_to_pandas():
    pd = pytest.importorskip("pandas")
    df = pmbc.run("step", duration_s=60.0).to_pandas()
    assert isinstance(df, pd.DataFrame) and "ph_out" in df.columns


def test_revision_is_the_command_lines(pmbc_cli):
    """pmbc.__revision__, the summaries' "revision" and `pmbc --version` name one build."""
    lines = pmbc_cli("--version").stdout.splitlines()
    assert lines[0] == f"pmbc {pmbc.__version__}"
    assert f"revision: {pmbc.__revision__}" in lines
    r = pmbc.run("step", duration_s=60.0)
    assert r.summary["revision"] == pmbc.__revision__
    assert list(r.summary)[:4] == ["pmbc_version", "revision", "build_type", "compiler"]
