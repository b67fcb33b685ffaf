"""The Python module against the CLI on the same inputs, its errors, and its arrays."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

import heliotrope

CLI = os.environ.get("HELIOTROPE_CLI", "heliotrope")


def cli_json(*args):
    out = subprocess.run([CLI, *args], check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def test_currents_match_the_cli_row_by_row():
    rng = np.random.default_rng(7)
    sun = rng.normal(size=(50, 3))
    sun[0] = (1.0, 0.0, 0.0)  # the boresight
    sun[1] = (-1.0, 0.2, 0.0)  # behind the sensor: all dark
    got = heliotrope.currents(sun)
    assert got.shape == (50, 4) and got.dtype == np.float64
    for row, expected in zip(sun, got):
        cli = cli_json("currents", "--sun", ",".join(repr(float(x)) for x in row), "--json")
        np.testing.assert_array_equal(expected, cli["currents"])


def test_currents_of_many_rows_of_every_length():
    # More rows than one task takes (the rows are shared among the cores), tiny and huge
    # ones among them (off the fast path): each row as the CLI computes it.
    rng = np.random.default_rng(3)
    sun = rng.normal(size=(100_000, 3)) * 10.0 ** rng.integers(-300, 300, size=(100_000, 1))
    got = heliotrope.currents(sun)
    for i in [0, 1, 32767, 32768, 65536, 99_999, *rng.integers(0, 100_000, size=20)]:
        cli = cli_json("currents", "--sun", ",".join(repr(float(x)) for x in sun[i]), "--json")
        np.testing.assert_array_equal(got[i], cli["currents"])
    # The first row that is no direction is the one named, whichever core met it first.
    sun[70_000] = 0.0
    sun[40_000] = (np.inf, 0.0, 0.0)
    with pytest.raises(ValueError, match=r"sun_s\[40000\].*non-finite"):
        heliotrope.currents(sun)


def test_currents_take_the_configuration_as_the_cli_does():
    sun = np.array([[1.0, 0.3, 0.1]])
    for set_ in ({"sensor.alpha_m_deg": 40.0}, ["sensor.alpha_m_deg=40"]):
        got = heliotrope.currents(sun, set=set_)
        cli = cli_json("currents", "--sun", "1,0.3,0.1", "--set", "sensor.alpha_m_deg=40", "--json")
        np.testing.assert_array_equal(got[0], cli["currents"])
    assert not np.array_equal(heliotrope.currents(sun, set={"sensor.alpha_m_deg": 5.0}), heliotrope.currents(sun))


@pytest.mark.parametrize("row, why", [((0.0, 0.0, 0.0), "is zero"), ((1.0, np.nan, 0.0), "non-finite")])
def test_currents_refuse_a_row_that_is_no_direction(row, why):
    sun = np.ones((5, 3))
    sun[3] = row
    with pytest.raises(ValueError, match=rf"sun_s\[3\].*{why}"):
        heliotrope.currents(sun)


def test_currents_refuse_a_wrong_shape_and_a_bad_key():
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        heliotrope.currents(np.ones((4, 2)))
    with pytest.raises(ValueError) as error:
        heliotrope.currents(np.ones((1, 3)), set={"sensor.alpha_m_deg": 200.0})
    cli = subprocess.run([CLI, "config", "--set", "sensor.alpha_m_deg=200.0"], capture_output=True, text=True)
    assert cli.returncode != 0
    assert str(error.value) in cli.stderr


def test_the_configurations_warnings_are_the_clis():
    with pytest.warns(UserWarning) as warned:
        heliotrope.config(set={"sensor.eps_pr_deg": 70.0})
    cli = subprocess.run([CLI, "config", "--set", "sensor.eps_pr_deg=70.0"], capture_output=True, text=True)
    assert cli.returncode == 0
    assert [f"heliotrope: warning: {w.message}" for w in warned] == cli.stderr.splitlines()


def test_config_is_the_clis_every_key_nested():
    got = heliotrope.config(set={"sensor.alpha_m_deg": 72.0, "estimator.name": "model"})
    lines = subprocess.run([CLI, "config", "--set", "sensor.alpha_m_deg=72.0", "--set", "estimator.name=model"],
                           check=True, capture_output=True, text=True).stdout.splitlines()
    assert got["sensor"]["alpha_m_deg"] == 72.0
    assert got["estimator"]["name"] == "model"
    count = 0
    for line in lines:
        key = line.split(" = ")[0]
        node = got
        for part in key.split("."):
            node = node[part]
        count += 1
    assert count > 50


def cli_run(*args):
    """The CLI's stdout as JSON, whatever its exit status (recover prints a refused reading's
    object, then exits 2)."""
    out = subprocess.run([CLI, *args], capture_output=True, text=True).stdout
    return json.loads(out)


def as_number(value):
    return np.nan if value is None else value


def assert_same(got, expected):
    """Equal, NaN equal to NaN (JSON's null and an empty CSV field are NaN in the arrays)."""
    np.testing.assert_array_equal(np.asarray(got), np.asarray(expected))


READINGS = np.array([
    [0.31, 0.12, 0.25, 0.20],   # all four lit
    [0.0, 0.0, 0.0, 0.0],       # no Sun
    [0.5, 0.0, 0.3, 0.0],       # two faces
    [0.9, 0.0, 0.0, 0.0],       # one face
    [0.9, 0.9, 0.9, 0.9],       # no direction gives it
    [0.2, -0.1, 0.1, 0.1],      # refused by the CLI: negative
    [0.2, np.nan, 0.1, 0.1],    # refused: not finite
    [3.0, 0.1, 0.1, 0.1],       # refused: over range
])


@pytest.mark.parametrize("estimator", [None, "paper", "model", "wls"])
def test_recover_matches_the_cli_row_by_row(estimator):
    got = heliotrope.recover(READINGS, estimator)
    n = len(READINGS)
    assert got["sun_s"].shape == (n, 3) and got["sun_s"].dtype == np.float64
    for key, dtype in [("alpha_deg", np.float64), ("phi_deg", np.float64), ("lit", np.int64),
                       ("unique", np.bool_), ("spread_deg", np.float64), ("residual", np.float64)]:
        assert got[key].shape == (n,) and got[key].dtype == dtype, key
    assert got["status"].dtype.kind == "U"
    statuses = set()
    for i, row in enumerate(READINGS):
        args = ["recover", "--currents", ",".join(repr(float(x)) for x in row), "--json"]
        cli = cli_run(*args, *(["--estimator", estimator] if estimator else []))
        statuses.add(cli["status"])
        assert got["status"][i] == cli["status"], i
        assert_same(got["sun_s"][i], [np.nan] * 3 if cli["sun_s"] is None else cli["sun_s"])
        for key in ("alpha_deg", "phi_deg", "residual"):
            assert_same(got[key][i], as_number(cli[key]))
        assert got["lit"][i] == cli["lit"]
        assert got["unique"][i] == cli.get("unique", False)
        assert_same(got["spread_deg"][i], as_number(cli.get("spread_deg")))
    assert {"ok", "no_sun", "negative", "not_finite", "over_range"} <= statuses
    if estimator in (None, "model"):  # the estimators that fit the model say so
        assert "inconsistent" in statuses


def test_recover_round_trips_the_currents_of_a_grid():
    alpha = np.radians(np.linspace(1.0, 59.0, 30))
    phi = np.radians(np.linspace(-180.0, 180.0, 30))
    a, p = np.meshgrid(alpha, phi)
    sun = np.stack([np.cos(a), np.sin(a) * np.cos(p), np.sin(a) * np.sin(p)], axis=-1).reshape(-1, 3)
    got = heliotrope.recover(heliotrope.currents(sun), "model")
    assert (got["status"] == "ok").all()
    np.testing.assert_allclose(got["sun_s"], sun, atol=1e-9)


def test_recover_refuses_a_wrong_shape_and_an_unknown_estimator():
    with pytest.raises(ValueError, match=r"\(N, 4\)"):
        heliotrope.recover(np.ones((3, 3)))
    with pytest.raises(ValueError) as error:
        heliotrope.recover(np.ones((1, 4)), "nope")
    cli = subprocess.run([CLI, "recover", "--currents", "1,1,1,1", "--estimator", "nope"],
                         capture_output=True, text=True)
    assert cli.returncode == 2
    assert str(error.value) == "estimator: " + cli.stderr.split("--estimator: ")[1].split(" (see --help)")[0]


def test_simulate_has_the_keys_and_values_of_the_cli():
    for kwargs, args in [({}, []),
                         ({"case": 4, "seed": 9}, ["--case", "4", "--seed", "9"]),
                         ({"set": {"estimator.name": "paper"}}, ["--set", "estimator.name=\"paper\""])]:
        got = heliotrope.simulate(**kwargs)
        assert got == cli_json("simulate", "--json", *args)
        assert list(got) == list(cli_json("simulate", "--json", *args))


def read_csv(path):
    with open(path) as f:
        header = f.readline().rstrip("\n").split(",")
        rows = [line.rstrip("\n").split(",") for line in f]
    return header, rows


def assert_columns_equal(arrays, header, rows):
    """The arrays against the CSV's columns: numbers exactly (CSV has them in shortest round-
    trip form), empty fields as NaN, flags and texts as written."""
    assert list(arrays) == header
    for k, name in enumerate(header):
        column = arrays[name]
        assert column.shape == (len(rows),), name
        fields = [row[k] for row in rows]
        if column.dtype == np.bool_:
            assert column.tolist() == [f == "true" for f in fields], name
        elif column.dtype.kind == "U":
            assert column.tolist() == fields, name
        elif column.dtype.kind in "iu":
            assert column.tolist() == [int(f) for f in fields], name
        else:
            assert column.dtype == np.float64, name
            assert_same(column, [float(f) if f else np.nan for f in fields])


def test_simulate_trace_is_trace_csv(tmp_path):
    scenario = os.path.join(os.path.dirname(__file__), "..", "..", "scenarios", "lunar_orbit.toml")
    got = heliotrope.simulate(config=scenario, case=2, trace=True)
    subprocess.run([CLI, "simulate", "--config", scenario, "--case", "2", "--out", str(tmp_path)],
                   check=True, capture_output=True)
    header, rows = read_csv(tmp_path / "trace.csv")
    trace = got.pop("trace")
    assert_columns_equal(trace, header, rows)
    assert trace["lit"].dtype == np.int64 and trace["mode"].dtype.kind == "U"
    assert np.isnan(trace["alpha_est_deg"]).any() and not np.isnan(trace["alpha_est_deg"]).all()
    assert got == cli_json("simulate", "--config", scenario, "--case", "2", "--json")


def test_simulate_refuses_what_the_cli_refuses():
    with pytest.raises(ValueError, match="seed goes with case"):
        heliotrope.simulate(seed=3)
    with pytest.raises(ValueError, match="case = -1"):
        heliotrope.simulate(case=-1)
    with pytest.raises(ValueError) as error:
        heliotrope.simulate(set={"sim.step_s": -1.0})
    cli = subprocess.run([CLI, "simulate", "--set", "sim.step_s=-1.0"], capture_output=True, text=True)
    assert cli.returncode == 2 and str(error.value) in cli.stderr


def test_campaign_is_the_clis(tmp_path):
    scenario = os.path.join(os.path.dirname(__file__), "..", "..", "scenarios", "lunar_orbit.toml")
    sets = {"dispersion.fault_probability": 0.5}
    got = heliotrope.campaign(24, seed=5, threads=2, config=scenario, set=sets)
    subprocess.run([CLI, "campaign", "--cases", "24", "--seed", "5", "--threads", "2", "--config", scenario,
                    "--set", "dispersion.fault_probability=0.5", "--out", str(tmp_path)],
                   check=True, capture_output=True)
    header, rows = read_csv(tmp_path / "cases.csv")
    rows.sort(key=lambda row: int(row[0]))
    assert_columns_equal(got["cases"], header, rows)
    assert got["cases"]["case"].tolist() == list(range(24))
    assert got["cases"]["seed"].dtype == np.uint64
    assert (got["cases"]["fault"] != "none").any()
    with open(tmp_path / "summary.json") as f:
        cli = json.load(f)
    timing, cli_timing = got["summary"].pop("timing"), cli.pop("timing")
    assert got["summary"] == cli
    assert set(timing) == set(cli_timing) and timing["cases_run"] == 24 and timing["threads"] == 2


def test_campaign_refuses_what_the_cli_refuses():
    for kwargs, what in [({"cases": 0}, "cases = 0"), ({"cases": 3, "threads": -1}, "threads = -1"),
                         ({"cases": 3, "seed": 2**63}, "seed = "),
                         ({"cases": 3, "threads": 2000}, "threads = 2000")]:
        with pytest.raises(ValueError, match=what):
            heliotrope.campaign(**kwargs)


def test_long_calls_release_the_gil():
    # Two threads simulate while this one keeps running Python: it runs in the middle of
    # both runs only if neither holds the GIL. (Holding it, the runs would leave this thread
    # no time at all while they are inside the library.)
    import threading
    import time
    long_run = {"sim.stop_at_success": False, "sim.time_limit_s": 60000.0}
    spans = {}

    def run(name):
        start = time.perf_counter()
        heliotrope.simulate(set=long_run)
        spans[name] = (start, time.perf_counter())

    threads = [threading.Thread(target=run, args=(name,)) for name in ("a", "b")]
    ticks = []
    for t in threads:
        t.start()
    while any(t.is_alive() for t in threads):
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    for t in threads:
        t.join()
    (a0, a1), (b0, b1) = spans["a"], spans["b"]
    assert max(a0, b0) < min(a1, b1), "the two runs overlap"
    for start, end in spans.values():
        third = (end - start) / 3
        assert any(start + third < t < end - third for t in ticks)


def test_ctrl_c_stops_a_campaign():
    import _thread
    import threading
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            heliotrope.campaign(100_000, threads=2)  # minutes, uninterrupted
    finally:
        timer.cancel()


def test_quickstart_example_runs(tmp_path):
    example = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "python", "quickstart.py")
    env = dict(os.environ, MPLBACKEND="Agg")
    out = subprocess.run([sys.executable, example, "--out", str(tmp_path), "--cases", "200"],
                         check=True, capture_output=True, text=True, env=env).stdout
    assert "success" in out
    for name in ("currents.png", "turn.png"):
        assert (tmp_path / name).stat().st_size > 10_000
