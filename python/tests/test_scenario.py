"""ridelab.Scenario, simulate and reproduce: the same metrics as `ridelab simulate`, edits
validated as the command line validates overrides, errors with file, line and key."""

import csv
import json

import numpy as np
import pytest

import ridelab


@pytest.fixture(scope="module")
def paper_cli(source, cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "paper"
    cli("simulate", source / "data/paper.toml", "--out", out, "--no-figures")
    return out


def test_run_gives_the_metrics_of_ridelab_simulate(source, paper_cli):
    study = ridelab.Scenario.load(source / "data/paper.toml").run()
    expected = json.loads((paper_cli / "metrics.json").read_text())
    assert list(study) == ["passive", "fuzzy", "pid"]  # the scenario's order
    for name, run in study.items():
        assert run.metrics == expected["systems"][name], name  # every number, every bit
    expected.pop("figures", None)
    assert study.metrics == expected


def test_traces_are_the_trace_files(source, paper_cli):
    study = ridelab.simulate(source / "data/paper.toml")
    for name, run in study.items():
        with open(paper_cli / "traces" / f"{name}.csv") as f:
            rows = list(csv.reader(f))
        header, values = rows[0], np.array(rows[1:], dtype=float)
        assert list(run.trace) == header
        for k, column in enumerate(header):
            a = run.trace[column]
            assert a.dtype == np.float64 and a.shape == (len(values),)
            # the CSV holds 9 significant digits
            np.testing.assert_allclose(a, values[:, k], rtol=1e-8, atol=1e-12, err_msg=column)


def test_tables_as_the_csv_files(source, paper_cli):
    study = ridelab.simulate(source / "data/paper.toml", traces=False)
    assert all(run.trace is None for run in study.values())
    with open(paper_cli / "table3.csv") as f:
        t3 = list(csv.DictReader(f))
    assert [(r["system"], r["signal"]) for r in study.table3] == \
        [(r["system"], r["signal"]) for r in t3]
    for mine, theirs in zip(study.table3, t3):
        assert float(theirs["reduction_percent"]) == pytest.approx(mine["reduction_percent"],
                                                                  rel=1e-8)
    assert len(study.table2) == 9


def test_edits_are_validated_and_give_the_overridden_run(source, cli, tmp_path):
    s = ridelab.Scenario.load(source / "data/paper.toml")
    assert s.controllers.names() == ["passive", "fuzzy", "pid"]
    assert s["vehicle.body_mass_kg"] == 500
    s["vehicle.body_mass_kg"] = 800
    s.controllers["pid"]["kp"] = 5000
    assert s["vehicle.body_mass_kg"] == 800 and s["controllers.pid.kp"] == 5000
    assert s.controllers[2]["kp"] == 5000
    assert s.overrides == [("vehicle.body_mass_kg", "800"), ("controllers.pid.kp", "5000")]
    # the same edits through the command line's overrides (a scenario's text, then simulate)
    edited = tmp_path / "edited.toml"
    edited.write_text(s.text())
    out = tmp_path / "out"
    cli("simulate", edited, "--out", out, "--no-figures")
    expected = json.loads((out / "metrics.json").read_text())
    study = s.run(traces=False)
    for name in study:
        assert study[name].metrics == expected["systems"][name], name
    # a bad value: the command line's message, and the edit is not kept
    with pytest.raises(ridelab.ScenarioError) as e:
        s["vehicle.body_mass_kg"] = -1
    err = e.value
    assert err.key == "vehicle.body_mass_kg" and err.overridden and err.line is None
    assert err.file == str(source / "data/paper.toml")
    assert "(as overridden): must be" in str(err)
    assert s["vehicle.body_mass_kg"] == 800
    with pytest.raises(ridelab.ScenarioError) as e:
        s["vehicle.wings"] = 2
    assert e.value.key is not None and "wings" in str(e.value)
    with pytest.raises(KeyError):
        s.controllers["lqr"]
    with pytest.raises(TypeError):
        s["vehicle.body_mass_kg"] = {"a": 1}
    assert "vehicle.body_mass_kg" in s.keys() and "controllers.pid.kp" in s.keys()


def test_scenario_errors_carry_file_line_and_key(tmp_path, source):
    text = (source / "data/paper.toml").read_text()
    lines = text.splitlines()
    at = next(i for i, line in enumerate(lines) if line.startswith("body_mass_kg"))
    lines[at] = "body_mass_kg = -3"
    bad = tmp_path / "bad.toml"
    bad.write_text("\n".join(lines) + "\n")
    # the .fis path is relative to the scenario's folder: give the absolute one
    bad.write_text(bad.read_text().replace('"paper.fis"', f'"{source / "data/paper.fis"}"'))
    with pytest.raises(ridelab.ScenarioError) as e:
        ridelab.Scenario.load(bad)
    err = e.value
    assert (err.file, err.line, err.key) == (str(bad), at + 1, "vehicle.body_mass_kg")
    assert not err.overridden and str(err).startswith(f"{bad}:{at + 1}: vehicle.body_mass_kg: ")
    syntax = tmp_path / "syntax.toml"
    syntax.write_text("name = \n")
    with pytest.raises(ridelab.ScenarioError) as e:
        ridelab.Scenario.load(syntax)
    assert e.value.line == 1 and e.value.key is None
    with pytest.raises(ridelab.ScenarioError) as e:
        ridelab.Scenario.load(tmp_path / "missing.toml")
    assert "cannot open" in str(e.value)


def test_reproduce_returns_tables_two_and_three(source, paper_cli):
    r = ridelab.reproduce()
    assert {row["system"] for row in r["table2"]} == {"passive", "fuzzy", "pid"}
    assert {row["system"] for row in r["table3"]} == {"fuzzy", "pid"}
    assert r["comparison"] and {"paper", "ridelab", "difference_percent", "note"} <= \
        set(r["comparison"][0])
    # as `ridelab reproduce` writes paper_comparison.csv
    with open(paper_cli / "table2.csv") as f:
        t2 = list(csv.DictReader(f))
    for mine, theirs in zip(r["table2"], t2):
        assert mine["system"] == theirs["system"] and mine["signal"] == theirs["signal"]
        assert float(theirs["width"]) == pytest.approx(mine["width"], rel=1e-8)


def test_modes_are_ridelab_modes(source, cli):
    expected = json.loads(cli("modes", source / "data/paper.toml").stdout)
    assert ridelab.Scenario.load(source / "data/paper.toml").modes() == expected


def test_frontier_is_ridelab_frontiers_json(source, cli, tmp_path):
    path = source / "data/iso-c-72kmh.toml"
    out = tmp_path / "frontier"
    cli("frontier", path, "--out", out, "--no-figures")
    expected = json.loads((out / "frontier.json").read_text())
    got = ridelab.Scenario.load(path).frontier()
    points, passive = got.pop("points"), got.pop("passive_curve")
    assert got == expected
    assert points["travel_rms_m"].shape == points["aw_m_s2"].shape
    assert points["travel_rms_m"].size == expected["frontier_points"]
    assert np.all(np.diff(points["travel_rms_m"]) > 0)
    assert passive["damping_scale"].size == passive["aw_m_s2"].size > 10
    with pytest.raises(ridelab.ScenarioError):  # a step road has no frontier
        ridelab.Scenario.load(source / "data/paper.toml").frontier()



@pytest.mark.parametrize("edits", [
    {"vehicle.spring_rate_N_per_m": 0},
    {"vehicle.damping_N_s_per_m": 0, "vehicle.tyre_damping_N_s_per_m": 0},
])
def test_frontier_of_a_car_that_never_settles_is_a_scenario_error(source, edits):
    s = ridelab.Scenario.load(source / "data/iso-c-72kmh.toml")
    for key, value in edits.items():
        s[key] = value
    with pytest.raises(ridelab.ScenarioError, match="not asymptotically stable"):
        s.frontier()


def test_a_trace_too_large_for_memory_is_refused_before_the_run(source):
    s = ridelab.Scenario.load(source / "data/paper.toml")
    with pytest.raises(ridelab.ScenarioError, match="simulation.duration_s") as e:
        s["simulation.duration_s"] = 5e5  # checked as it is set, the edit dropped
    assert "GiB" in str(e.value) and "controller_rate_hz" in str(e.value)
    assert s["simulation.duration_s"] == 5.0
    s["simulation.duration_s"] = 0.1
    assert s.run(traces=False)  # the scenario still runs


def test_ctrl_c_stops_a_run_with_keyboard_interrupt(source):
    import signal
    import threading

    s = ridelab.Scenario.load(source / "data/paper.toml")
    s["simulation.duration_s"] = 600  # about a second per controller
    s["metrics.profiles"] = []
    timer = threading.Timer(0.2, lambda: signal.raise_signal(signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            s.run(traces=False)
    finally:
        timer.cancel()
    # the interrupt is not left pending: the next run is whole
    s["simulation.duration_s"] = 5
    assert list(s.run(traces=False)) == ["passive", "fuzzy", "pid"]


def test_kinds_are_the_command_lines_and_each_runs(source, cli):
    # the four registries as the command line lists them, in the same order
    expected = json.loads(cli("scenario", "kinds", "--format", "json").stdout)
    assert ridelab.kinds() == expected
    assert list(expected) == ["vehicle", "road", "controller", "actuator"]
    # every vehicle kind has a shipped scenario and its metrics in the catalog (`ridelab metrics
    # list SCENARIO`); the quarter car is the default model
    shipped = sorted((source / "data").rglob("*.toml"))
    for model in expected["vehicle"]:
        scenario = next((f for f in shipped if f'model = "{model}"' in f.read_text()), None)
        assert scenario is not None, f"no shipped scenario has the vehicle model {model}"
        listed = json.loads(cli("metrics", "list", scenario, "--format", "json").stdout)
        assert any(m["name"] == "iso2631_aw_m_s2" for m in listed), (model, scenario)
