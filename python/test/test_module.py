"""The Python module against the CLI on the same inputs, its errors, and its arrays."""

import json
import os
import subprocess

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
