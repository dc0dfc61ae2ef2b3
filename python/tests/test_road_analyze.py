"""ridelab.road.iso8608 and ridelab.analyze against `ridelab road iso8608` and `ridelab
analyze`."""

import csv
import io
import json

import numpy as np
import pytest

import ridelab


def test_iso8608_is_the_command_lines_road(cli):
    x, h = ridelab.road.iso8608("D", 250.0, 0.05, 42)
    assert x.shape == h.shape == (5001,) and x.dtype == h.dtype == np.float64
    p = cli("road", "iso8608", "--class", "D", "--length-m", 250, "--step-m", 0.05, "--seed", 42)
    rows = np.array(list(csv.reader(io.StringIO(p.stdout)))[1:], dtype=float)
    np.testing.assert_allclose(x, rows[:, 0], rtol=1e-8, atol=1e-12)
    np.testing.assert_allclose(h, rows[:, 1], rtol=1e-8, atol=1e-12)
    # the same seed, the same road; another seed, another
    assert np.array_equal(ridelab.road.iso8608("D", 250.0, 0.05, 42)[1], h)
    assert not np.array_equal(ridelab.road.iso8608("D", 250.0, 0.05, 43)[1], h)


@pytest.mark.parametrize("kwargs,needle", [
    (dict(cls="Z"), "cls"), (dict(step_m=-1), "step_m"), (dict(seed=-1), "seed"),
    (dict(length_m=float("nan")), "length_m")])
def test_iso8608_bad_arguments(kwargs, needle):
    with pytest.raises(ValueError) as e:
        ridelab.road.iso8608(**kwargs)
    assert needle in str(e.value)


def test_analyze_is_the_command_lines_summary(cli, tmp_path):
    rng = np.random.default_rng(4)
    t = np.arange(20000) / 1000.0
    a = np.sin(2 * np.pi * 3 * t) + 0.3 * rng.standard_normal(t.size)
    trace = tmp_path / "log.csv"
    with open(trace, "w") as f:
        f.write("t_s,body_accel_m_s2\n")
        for ti, ai in zip(t, a):
            f.write(f"{ti!r},{ai!r}\n")
    expected = json.loads(cli("analyze", trace).stdout)
    dt = (t[-1] - t[0]) / (t.size - 1)  # as the command line takes the step
    got = ridelab.analyze(a, dt)
    for key in ("iso2631_aw_m_s2", "vdv_m_s1_75", "rms_m_s2", "peak_m_s2", "crest_factor",
                "weighted_peak_m_s2", "weighted_crest_factor", "comfort", "samples"):
        assert got[key] == expected[key], key
    mine, theirs = got["cargo_protection"], expected["cargo_protection"]
    mine.pop("column"), theirs.pop("column")
    mine.pop("signal"), theirs.pop("signal")
    assert mine == theirs
    s = got["spectra"]
    assert s["psd_frequency_hz"].shape == s["psd_g2_per_hz"].shape
    assert s["srs_g"].shape == s["srs_frequency_hz"].shape
    # one profile, by name
    one = ridelab.analyze(a, dt, profiles=["astm-d4169-truck-al2"])
    assert [p["name"] for p in one["cargo_protection"]["profiles"]] == ["astm-d4169-truck-al2"]
    assert "astm-d4169-truck-al2" in ridelab.builtin_profiles()


def test_analyze_bad_input():
    with pytest.raises(ValueError, match="at least 8"):
        ridelab.analyze(np.zeros(5), 0.001)
    with pytest.raises(ValueError, match="dt"):
        ridelab.analyze(np.zeros(100), 0.0)
    with pytest.raises(ValueError, match="accel"):
        ridelab.analyze(np.array([0.0] * 50 + [np.nan] * 50), 0.001)
    with pytest.raises(ValueError, match="fatigue_b"):
        ridelab.analyze(np.sin(np.arange(5000) / 10.0), 0.001, fatigue_b=100)
    with pytest.raises(ValueError, match="unknown profile"):
        ridelab.analyze(np.zeros(5000), 0.001, profiles=["nope"])
    with pytest.raises(ValueError, match="unknown option"):
        ridelab.analyze(np.zeros(5000), 0.001, bogus=1)
    # too short for the packaging analyses, none asked for: a note, the comfort metrics stand
    short = ridelab.analyze(np.sin(np.arange(40) / 3.0), 0.001)
    assert "cargo_protection_note" in short and short["rms_m_s2"] > 0


def test_analyze_of_a_study_trace_is_its_own_comfort(source):
    # with the velocity the acceleration is the rate of, each period's mean acceleration: the
    # study's own a_w and VDV, every bit (docs/metrics.md); from the samples alone, not quite
    study = ridelab.simulate(source / "data/paper.toml")
    for name, run in study.items():
        t = run.trace["t_s"]
        dt = 1.0 / 1000.0
        assert t[1] - t[0] == pytest.approx(dt)
        a, v = run.trace["body_accel_m_s2"], run.trace["body_velocity_m_s"]
        got = ridelab.analyze(a, dt, velocity=v)
        ride = run.metrics["ride"]
        assert got["iso2631_aw_m_s2"] == ride["iso2631_aw_m_s2"], name
        assert got["vdv_m_s1_75"] == ride["vdv_m_s1_75"], name
        assert got["peak_m_s2"] == ride["body_accel_peak_m_s2"], name
    with pytest.raises(ValueError, match="velocity"):
        ridelab.analyze(np.zeros(100), 0.001, velocity=np.zeros(99))
    with pytest.raises(ValueError, match="velocity"):
        ridelab.analyze(np.zeros(100), 0.001, velocity=np.array([0.0] * 50 + [1e5] * 50))
