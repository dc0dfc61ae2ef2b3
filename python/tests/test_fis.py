"""ridelab.Fis: the golden data, bit-identity with the command line, shapes and dtypes, errors,
threads and the GIL, and no leak over many calls."""

import csv
import os
import pathlib
import threading
import time

import numpy as np
import pytest

import ridelab


def golden_cases(source):
    out = []
    for data in sorted((source / "tests/golden/data").glob("*.csv")):
        fis = source / "tests/golden/fis" / (data.stem + ".fis")
        if fis.exists():
            out.append((fis, data))
    return out


def read_golden(path):
    rows = [list(map(float, r)) for r in csv.reader(
        line for line in open(path) if line.strip() and not line.startswith("#"))]
    return np.array(rows)


def test_golden_data_as_the_cpp_golden_test_holds_it(source):
    cases = golden_cases(source)
    assert len(cases) >= 8
    for fis_path, data_path in cases:
        fis = ridelab.Fis(fis_path)
        g = read_golden(data_path)
        n_in, n_out = len(fis.inputs), len(fis.outputs)
        assert g.shape[1] == n_in + 2 * n_out, fis_path.name
        for k, points in enumerate((101, 1001)):
            y = fis.evaluate(g[:, :n_in], points=points)
            expected = g[:, n_in + k * n_out: n_in + (k + 1) * n_out]
            scale = np.array([max(1.0, abs(v["range"][0]), abs(v["range"][1]))
                              for v in fis.outputs])
            # tests/fuzzy/golden_test.cpp's tolerance: Octave's linspace and sums differ in
            # the last bits
            np.testing.assert_allclose(y, expected, rtol=0, atol=1e-11 * scale.max(),
                                       err_msg=f"{fis_path.name} points={points}")


@pytest.mark.parametrize("centroid,points,policy", [
    ("sampled", 101, "clamp"), ("sampled", 1001, "as_is"), ("exact", 101, "clamp")])
def test_bit_identical_to_ridelab_fis_eval(source, cli, centroid, points, policy):
    for fis_path, data_path in golden_cases(source)[:6] + [(source / "data/paper.fis", None)]:
        fis = ridelab.Fis(fis_path)
        lo = np.array([v["range"][0] for v in fis.inputs])
        hi = np.array([v["range"][1] for v in fis.inputs])
        rng = np.random.default_rng(7)
        # inside the ranges and 20% beyond them on both sides
        x = lo + (hi - lo) * rng.uniform(-0.2, 1.2, (200, len(lo)))
        text = "\n".join(" ".join(repr(float(v)) for v in row) for row in x) + "\n"
        p = cli("fis", "eval", fis_path, "--centroid", centroid, "--points", points,
                "--out-of-range", policy.replace("_", "-"), input=text, check=False)
        if p.returncode != 0:  # exact mode refused by this FIS: the module must refuse it too
            assert centroid == "exact" and p.returncode == 2, p.stderr
            with pytest.raises(ridelab.FisError):
                fis.evaluate(x, centroid=centroid, points=points, out_of_range=policy)
            continue
        expected = np.array([[float(v) for v in line.split()] for line in p.stdout.splitlines()])
        y = fis.evaluate(x, centroid=centroid, points=points, out_of_range=policy)
        assert y.shape == expected.shape
        assert np.array_equal(y, expected, equal_nan=True), fis_path.name  # every bit


@pytest.fixture(scope="module")
def paper(source):
    return ridelab.Fis(source / "data/paper.fis")


def test_properties(paper):
    assert paper.name == "paper" and paper.type == "mamdani"
    assert [v["name"] for v in paper.inputs] == ["deflection", "velocity", "acceleration"]
    assert [v["name"] for v in paper.outputs] == ["force"]
    assert len(paper.rules) == 50
    assert paper.rules[0].startswith("if deflection is")
    term = paper.inputs[0]["terms"][0]
    assert set(term) == {"name", "type", "params"} and isinstance(term["params"], list)
    assert len(paper.inputs[0]["range"]) == 2
    assert "50 rules" in repr(paper)


def test_shapes_and_dtypes(paper):
    rng = np.random.default_rng(3)
    x = rng.uniform(-1, 1, (40, 3))
    y = paper.evaluate(x)
    assert y.shape == (40, 1) and y.dtype == np.float64
    one = paper.evaluate(x[5])
    assert one.shape == (1,) and one[0] == y[5, 0]
    assert paper.evaluate(list(x[5]))[0] == y[5, 0]  # a list
    # float32 input: converted, evaluated at the float32 values
    x32 = x.astype(np.float32)
    assert np.array_equal(paper.evaluate(x32), paper.evaluate(x32.astype(np.float64)))
    # non-contiguous: a column-reversed view, a strided view, a Fortran-ordered copy
    wide = np.ascontiguousarray(x[:, ::-1])
    assert np.array_equal(paper.evaluate(wide[:, ::-1]), y)
    assert np.array_equal(paper.evaluate(x[::2]), y[::2])
    assert np.array_equal(paper.evaluate(np.asfortranarray(x)), y)
    # integers
    assert paper.evaluate(np.zeros((2, 3), dtype=np.int64)).shape == (2, 1)
    # empty batches
    assert paper.evaluate(np.empty((0, 3))).shape == (0, 1)
    assert paper.rule_strengths(np.empty((0, 3))).shape == (0, 50)
    # rule strengths
    s = paper.rule_strengths(x)
    assert s.shape == (40, 50) and s.min() >= 0 and s.max() <= 1
    assert np.array_equal(paper.rule_strengths(x[7]), s[7])
    # NaN gives NaN, and does not disturb the other rows
    bad = x.copy()
    bad[3, 1] = np.nan
    yb = paper.evaluate(bad)
    assert np.isnan(yb[3, 0]) and np.array_equal(np.delete(yb, 3, 0), np.delete(y, 3, 0))


@pytest.mark.parametrize("x,needle", [
    ([1.0, 2.0], "expected 3 values"),
    (np.zeros((4, 2)), "expected shape (n, 3)"),
    (np.zeros((2, 2, 3)), "1-D or 2-D"),
    ([], "expected 3 values"),
])
def test_bad_shapes_are_value_errors(paper, x, needle):
    with pytest.raises(ValueError, match=None) as e:
        paper.evaluate(x)
    assert needle in str(e.value)


@pytest.mark.parametrize("x,needle", [
    ([None, 1, 2], "NoneType"),           # was a NaN output
    (["a", "b", "c"], "<U1"),             # was pybind11's list of signatures
    ([[0.0, 1.0, None], [0, 0, 0]], "NoneType"),
    ([1j, 0, 0], "complex"),
    ({"a": 1}, "dict"),
])
def test_inputs_that_are_not_numbers_are_type_errors(paper, x, needle):
    for call in (paper.evaluate, paper.rule_strengths):
        with pytest.raises(TypeError) as e:
            call(x)
        assert str(e.value).startswith("x: expected numbers") and needle in str(e.value)


def test_bytes_that_are_not_utf8_are_fis_errors(paper):
    text = paper.text().encode("utf-8")
    assert ridelab.Fis(text).name == paper.name
    bad = text.replace(b"[System]", b"[System]\n# \xff\xfe")
    with pytest.raises(ridelab.FisError) as e:
        ridelab.Fis(bad)
    assert e.value.file == "<bytes>" and "not UTF-8" in str(e.value) and "\\xff" in str(e.value)


def test_bad_options_are_value_errors(paper):
    with pytest.raises(ValueError, match="centroid"):
        paper.evaluate([0, 0, 0], centroid="middle")
    with pytest.raises(ValueError, match="out_of_range"):
        paper.evaluate([0, 0, 0], out_of_range="wrap")
    with pytest.raises(ValueError, match="points"):
        paper.evaluate([0, 0, 0], points=1)
    for huge in (2**62 + 1, 2**64, 2**70):  # named as given, never clamped or wrapped
        with pytest.raises(ValueError, match=f"points: expected 2 ... 10000000, got {huge}"):
            paper.evaluate([0, 0, 0], points=huge)
    with pytest.raises(ValueError, match="points: expected 2 ... 10000000, got -3"):
        paper.evaluate([0, 0, 0], points=-3)
    with pytest.raises(ValueError, match="threads"):
        paper.evaluate([0, 0, 0], threads=-1)
    with pytest.raises(TypeError):
        paper.evaluate([["a", "b", "c"]])
    with pytest.raises(TypeError):
        ridelab.Fis(42)


def test_fis_errors_carry_file_and_line(tmp_path, source):
    text = (source / "data/paper.fis").read_text()
    lines = text.splitlines()
    at = next(i for i, line in enumerate(lines) if line.startswith("NumInputs"))
    lines[at] = "NumInputs=x"
    bad = "\n".join(lines) + "\n"
    with pytest.raises(ridelab.FisError) as e:
        ridelab.Fis(bad)
    assert e.value.file == "<text>" and e.value.line == at + 1
    assert str(e.value).startswith(f"<text>:{at + 1}: ")
    path = tmp_path / "bad.fis"
    path.write_text(bad)
    with pytest.raises(ridelab.FisError) as e:
        ridelab.Fis(path)
    assert e.value.file == str(path) and e.value.line == at + 1
    with pytest.raises(ridelab.FisError) as e:
        ridelab.Fis(tmp_path / "missing.fis")
    assert e.value.file == str(tmp_path / "missing.fis") and e.value.line is None
    assert isinstance(e.value, ValueError)


def test_write_reads_back_the_same_fis(tmp_path, paper):
    out = tmp_path / "copy.fis"
    paper.write(out)
    again = ridelab.Fis(out)
    assert again.text() == paper.text()
    x = np.random.default_rng(5).uniform(-1, 1, (50, 3))
    assert np.array_equal(again.evaluate(x), paper.evaluate(x))
    assert ridelab.Fis(paper.text()).rules == paper.rules


def test_threads_give_the_same_bits_and_release_the_gil(paper):
    x = np.random.default_rng(11).uniform(-1.2, 1.2, (20001, 3))
    one = paper.evaluate(x)
    for threads in (2, 3, 0):
        assert np.array_equal(paper.evaluate(x, threads=threads), one)
        assert np.array_equal(paper.rule_strengths(x[:999], threads=threads),
                              paper.rule_strengths(x[:999]))
    # while a batch runs on another Python thread, this one keeps running: the GIL is released
    big = np.random.default_rng(12).uniform(-1, 1, (300000, 3))
    ticks = 0
    done = threading.Event()

    def work():
        paper.evaluate(big, threads=2)
        done.set()

    t = threading.Thread(target=work)
    t.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    t.join()
    assert ticks >= 3


def rss_kib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


def test_no_leak_over_a_hundred_thousand_calls(paper):
    import sys
    row = np.array([0.1, -0.2, 0.3])
    batch = np.random.default_rng(2).uniform(-1, 1, (8, 3))
    for _ in range(10000):  # warm up the allocators
        paper.evaluate(row)
        paper.rule_strengths(batch)
    refs = sys.getrefcount(row), sys.getrefcount(batch)
    before = rss_kib()
    for _ in range(100000):
        paper.evaluate(row)
        paper.rule_strengths(batch)
    grown = rss_kib() - before
    assert (sys.getrefcount(row), sys.getrefcount(batch)) == refs
    # 10^5 calls leaking even 16 bytes each would be 1.6 MB
    assert grown < 1024, f"RSS grew by {grown} KiB over 10^5 calls"


def test_reading_and_writing_odd_paths(tmp_path, paper):
    # a device without a size: read up to the cap, then refused (not read forever)
    with pytest.raises(ridelab.FisError, match="too large"):
        ridelab.Fis("/dev/zero")
    with pytest.raises(ValueError, match="null byte"):
        ridelab.Fis(str(tmp_path / "a.fis") + "\0junk")
    # a directory, a symbolic link: refused, nothing written
    (tmp_path / "dir").mkdir()
    with pytest.raises(ValueError, match="directory"):
        paper.write(tmp_path / "dir")
    victim = tmp_path / "victim.txt"
    victim.write_text("mine")
    (tmp_path / "link.fis").symlink_to(victim)
    with pytest.raises(ValueError, match="symbolic link"):
        paper.write(tmp_path / "link.fis")
    assert victim.read_text() == "mine"
    # a user's file named like a temporary one is left alone
    (tmp_path / "out.fis.tmp").write_text("keep")
    paper.write(tmp_path / "out.fis")
    assert (tmp_path / "out.fis.tmp").read_text() == "keep"
    assert sorted(p.name for p in tmp_path.iterdir()) == \
        ["dir", "link.fis", "out.fis", "out.fis.tmp", "victim.txt"]
    with pytest.raises(OSError):
        paper.write(tmp_path / "missing" / "x.fis")


def test_argument_types_are_type_errors(paper):
    x = np.zeros((4, 3))
    for bad in (1.5, "2", True):
        with pytest.raises(TypeError, match="threads"):
            paper.evaluate(x, threads=bad)
        with pytest.raises(TypeError, match="threads"):
            paper.rule_strengths(x, threads=bad)
    with pytest.raises(TypeError, match="points"):
        paper.evaluate(x, points=2.9)
    with pytest.raises(ValueError, match="points"):
        paper.evaluate(x, points=2**70)
    with pytest.raises(ValueError, match="threads"):
        paper.evaluate(x, threads=2**70)
    with pytest.raises(TypeError, match="srs_q"):
        ridelab.analyze(np.zeros(5000), 0.001, srs_q="x")
    one = ridelab.analyze(np.sin(np.arange(5000) / 7.0), 0.001, profiles="astm-d4169-truck-al1")
    assert [p["name"] for p in one["cargo_protection"]["profiles"]] == ["astm-d4169-truck-al1"]
