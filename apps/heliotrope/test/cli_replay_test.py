"""`heliotrope replay` (docs/report.md, "The replay"), and its page in headless Chromium.

The page is opened from disk with no server, in Chromium and in Firefox: it loads with no
console error or warning, the
scene is drawn (the canvas and a screenshot are far from blank), and the slider moved to the
end shows the run's final state: the Sun marker on the target marker within a few pixels, at
the angle the trace's last row gives; at the start, the trace's first angle. With an orbit the
Moon's disc is drawn. The scene's frames are decimated but keep every thruster that fired.
Bad traces and options are refused with the reason.
"""

import csv
import json
import math
import os
import re
import select
import shutil
import signal
import subprocess
import tempfile
import time
import urllib.parse

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
CLI = os.environ["HELIOTROPE_CLI"]
LUNAR = os.path.join(ROOT, "scenarios", "lunar_orbit.toml")
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
FIREFOX = shutil.which("firefox-esr") or shutil.which("firefox") or "/usr/bin/firefox-esr"
XVFB_RUN = shutil.which("xvfb-run") or "/usr/bin/xvfb-run"


def run(*args, check=True):
    r = subprocess.run([CLI, *args], capture_output=True, text=True)
    if check:
        assert r.returncode == 0, r.stderr
    return r


def rows_of(trace):
    with open(trace, newline="") as f:
        return list(csv.DictReader(f))


def chromium(tmp_path, url, *args):
    """Headless Chromium on `url` with WebGL in software; its stdout and stderr."""
    assert os.path.exists(CHROMIUM), "Debian's chromium is needed: tools/deps.sh installs it"
    profile = tempfile.mkdtemp(dir=tmp_path)
    r = subprocess.run(
        [CHROMIUM, "--headless=new", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader",
         "--enable-unsafe-swiftshader", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-quic",
         f"--user-data-dir={profile}", "--window-size=1200,800", "--enable-logging=stderr",
         "--virtual-time-budget=10000", *args, url],
        capture_output=True, text=True, timeout=180)
    return r


def self_test(tmp_path, page, *args):
    """The page's own account of itself (replay.html#selftest), and Chromium's log."""
    r = chromium(tmp_path, "file://" + str(page) + "#selftest", "--dump-dom", *args)
    match = re.search(r'<pre id="selftest">(.*?)</pre>', r.stdout, re.S)
    assert match and match.group(1), f"no self-test result; stderr:\n{r.stderr[-3000:]}"
    text = match.group(1).replace("&lt;", "<").replace("&gt;", ">").replace("&amp;", "&")
    return json.loads(text), r.stderr


def firefox_self_test(tmp_path, page, timeout_s=150):
    """The page's self-test in Firefox, in a virtual X display (Firefox's headless mode has no
    WebGL there): the result the page logs to the console, and Firefox's stderr."""
    for program, package in ((FIREFOX, "firefox-esr"), (XVFB_RUN, "xvfb")):
        assert os.path.exists(program), f"Debian's {package} is needed: tools/deps.sh installs it"
    profile = tempfile.mkdtemp(dir=tmp_path)
    with open(os.path.join(profile, "user.js"), "w") as f:
        f.write('user_pref("devtools.console.stdout.content", true);\n'
                'user_pref("browser.shell.checkDefaultBrowser", false);\n'
                'user_pref("datareporting.policy.dataSubmissionEnabled", false);\n'
                'user_pref("browser.aboutwelcome.enabled", false);\n')
    p = subprocess.Popen(
        [XVFB_RUN, "-a", "-s", "-screen 0 1280x900x24", FIREFOX, "--no-remote", "--profile",
         profile, "--width", "1200", "--height", "800", "file://" + str(page) + "#selftest"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)
    found, out, deadline = None, b"", time.monotonic() + timeout_s
    try:
        while found is None and time.monotonic() < deadline:
            ready, _, _ = select.select([p.stdout], [], [], 1.0)
            if ready:
                chunk = os.read(p.stdout.fileno(), 65536)
                if not chunk:
                    break
                out += chunk
                match = re.search(rb"heliotrope-selftest ([A-Za-z0-9%_.!~*'()-]+)", out)
                if match:
                    found = json.loads(urllib.parse.unquote(match.group(1).decode()))
    finally:
        os.killpg(p.pid, signal.SIGTERM)
        _, err = p.communicate(timeout=60)
    assert found is not None, f"no self-test result from Firefox; stderr:\n{err.decode()[-3000:]}"
    return found, err.decode(errors="replace")


def angle_to_target_deg(row):
    """The angle between the Sun in B and the target −Z."""
    s = [float(row[k]) for k in ("sun_b_x", "sun_b_y", "sun_b_z")]
    return math.degrees(math.acos(max(-1.0, min(1.0, -s[2] / math.hypot(*s)))))


def page_data(page):
    text = page.read_text()
    match = re.search(r'<script id="data" type="application/json">(.*?)</script>', text, re.S)
    return json.loads(match.group(1))


def console_errors(log):
    """Chromium's console lines that report an error."""
    return [line for line in log.splitlines()
            if "CONSOLE" in line and "heliotrope-selftest" not in line
            and re.search(r"error|uncaught", line, re.I)]


@pytest.fixture(scope="module")
def test_turn(tmp_path_factory):
    d = tmp_path_factory.mktemp("turn")
    run("simulate", "--out", str(d))
    out = run("replay", "--trace", str(d / "trace.csv"), "--out", str(d / "replay.html")).stdout
    return d, out


def test_the_test_turn_page_loads_renders_and_ends_with_the_sun_on_the_target(test_turn, tmp_path):
    d, out = test_turn
    page = d / "replay.html"
    assert f"wrote {page}" in out
    rows = rows_of(d / "trace.csv")
    result, log = self_test(tmp_path, page)
    assert result["errors"] == [] and result["warnings"] == [], result
    assert console_errors(log) == []
    assert result["three"] == "111" and result["webgl"]
    assert result["rows"] == len(rows)
    assert result["frames"] == min(len(rows), 2000)
    # Drawn: far more than the background colour.
    assert result["drawn_fraction"] > 0.03, result["drawn_fraction"]
    # The end: the slider at its end shows the last row, the Sun on the target.
    end = result["end"]
    assert end["t_s"] == pytest.approx(float(rows[-1]["t_s"]))
    assert end["sun_target_deg"] == pytest.approx(angle_to_target_deg(rows[-1]), abs=0.01)
    assert end["sun_target_px"] < 4.0, end
    assert rows[-1]["mode"] in end["hud"]
    # The same final state in the inertial frame.
    assert result["end_inertial"]["sun_target_deg"] == pytest.approx(end["sun_target_deg"],
                                                                      abs=0.01)
    # The start: far from the target, at the trace's first angle (85° off the boresight).
    start = result["start"]
    assert start["t_s"] == pytest.approx(float(rows[0]["t_s"]))
    assert start["sun_target_deg"] == pytest.approx(angle_to_target_deg(rows[0]), abs=0.01)
    assert start["sun_target_px"] > 100.0, start
    assert not start["moon_visible"] and not end["moon_visible"]


def test_the_page_works_in_firefox(test_turn, tmp_path):
    d, _ = test_turn
    rows = rows_of(d / "trace.csv")
    result, log = firefox_self_test(tmp_path, d / "replay.html")
    assert result["errors"] == [] and result["warnings"] == [], result
    assert not [line for line in log.splitlines() if "replay.html" in line and "error" in line.lower()]
    assert result["webgl"] and result["drawn_fraction"] > 0.03, result
    assert result["end"]["sun_target_deg"] == pytest.approx(angle_to_target_deg(rows[-1]), abs=0.01)
    assert result["end"]["sun_target_px"] < 4.0
    assert result["start"]["sun_target_deg"] == pytest.approx(angle_to_target_deg(rows[0]), abs=0.01)


def test_a_screenshot_of_the_page_is_not_blank(test_turn, tmp_path):
    import matplotlib.image as mpimg  # Debian's python3-matplotlib
    d, _ = test_turn
    shot = tmp_path / "shot.png"
    r = chromium(tmp_path, "file://" + str(d / "replay.html"), f"--screenshot={shot}")
    assert shot.exists(), r.stderr[-3000:]
    assert console_errors(r.stderr) == []
    image = mpimg.imread(str(shot))[:, :, :3]
    height, width, _ = image.shape
    assert (width, height) == (1200, 800)
    # The scene (left of the side panel): many pixels away from the background colour.
    background = [0x10 / 255, 0x14 / 255, 0x1c / 255]
    scene = image[: height - 60, : width - 360]
    far = (abs(scene - background).sum(axis=2) > 0.1).mean()
    assert far > 0.03, far
    # And the side panel's plots are drawn too.
    side = image[:, width - 330:]
    assert (abs(side - background).sum(axis=2) > 0.1).mean() > 0.05


def test_without_webgl_the_plots_and_the_controls_still_work(test_turn, tmp_path):
    d, _ = test_turn
    rows = rows_of(d / "trace.csv")
    result, _ = self_test(tmp_path, d / "replay.html", "--disable-webgl")
    assert not result["webgl"]
    assert any("WebGL" in e for e in result["errors"]), result["errors"]  # three.js says so
    assert "no WebGL context" in result["end"]["hud"]
    assert result["end"]["t_s"] == pytest.approx(float(rows[-1]["t_s"]))  # the slider works
    assert rows[-1]["mode"] in result["end"]["hud"]


def test_the_page_holds_everything_and_stays_modest(test_turn):
    d, _ = test_turn
    text = (d / "replay.html").read_text()
    # Offline: no address to fetch anything from.
    assert not re.search(r'(src|href)\s*=\s*["\']?(https?:)?//', text)
    assert "REVISION" in text and "OrbitControls" in text
    assert os.path.getsize(d / "replay.html") < 2_500_000


def test_the_scene_is_decimated_and_keeps_every_firing(tmp_path):
    run("simulate", "--out", str(tmp_path))
    page = tmp_path / "replay.html"
    run("replay", "--trace", str(tmp_path / "trace.csv"), "--out", str(page), "--frames", "50")
    rows = rows_of(tmp_path / "trace.csv")
    data = page_data(page)
    frames = data["frames"]
    assert len(frames["row"]) == 50 and frames["row"][0] == 0 and frames["row"][-1] == len(rows) - 1
    assert len(data["plots"]["t"]) == len(rows)  # the plots keep every row

    def mask(text):
        return 0 if text == "none" else sum(1 << (int(k) - 1) for k in text.split("+"))
    fired_any = 0
    previous = -1
    for j, i in enumerate(frames["row"]):
        expected = 0
        for k in range(previous + 1, i + 1):
            expected |= mask(rows[k]["thrusters"])
        assert frames["thrusters"][j] == expected, j
        fired_any |= expected
        previous = i
    assert fired_any != 0, "the test turn fires thrusters"
    # The currents are what the trace says, and a frame's row's own.
    for j in (0, 25, 49):
        i = frames["row"][j]
        for k in range(4):
            assert frames["i"][4 * j + k] == pytest.approx(float(rows[i][f"i_{k + 1}"]), abs=1e-6)


def test_a_trace_of_another_run_is_drawn_with_a_warning(tmp_path):
    run("simulate", "--case", "3", "--out", str(tmp_path))
    trace, page = str(tmp_path / "trace.csv"), str(tmp_path / "replay.html")
    r = run("replay", "--case", "3", "--trace", trace, "--out", page)
    assert "warning" not in r.stderr, r.stderr
    r = run("replay", "--trace", trace, "--out", page)
    assert "heliotrope: warning: --trace " in r.stderr and "give the run's own" in r.stderr
    r = run("replay", "--case", "4", "--trace", trace, "--out", page)
    assert "not where this configuration's run starts" in r.stderr


def test_a_lunar_orbit_draws_the_moon(tmp_path):
    run("simulate", "--config", LUNAR, "--out", str(tmp_path))
    rows = rows_of(tmp_path / "trace.csv")
    assert rows[0]["moon_radius_deg"] != ""
    page = tmp_path / "replay.html"
    run("replay", "--config", LUNAR, "--trace", str(tmp_path / "trace.csv"), "--out", str(page))
    result, log = self_test(tmp_path, page)
    assert result["errors"] == [] and result["warnings"] == [], result
    assert result["start"]["moon_visible"] and result["end"]["moon_visible"]
    assert result["end"]["sun_target_deg"] == pytest.approx(angle_to_target_deg(rows[-1]), abs=0.01)


def test_bad_traces_and_options_are_refused_with_the_reason(tmp_path):
    run("simulate", "--out", str(tmp_path))
    trace = tmp_path / "trace.csv"
    lines = trace.read_text().splitlines(keepends=True)
    header = lines[0].rstrip("\n").split(",")

    def refused(text, *expected, args=()):
        bad = tmp_path / "bad.csv"
        bad.write_text(text)
        r = run("replay", "--trace", str(bad), "--out", str(tmp_path / "bad.html"), *args,
                check=False)
        assert r.returncode == 2, r.stderr
        for e in expected:
            assert e in r.stderr, r.stderr
        assert not (tmp_path / "bad.html").exists()

    # An old trace without the currents' columns.
    old = [",".join(line.rstrip("\n").split(",")[: header.index("i_1")]) + "\n" for line in lines]
    refused("".join(old), "no column i_1")
    refused("", "no header")
    refused(lines[0], "no rows")

    def with_cell(row, name, value):
        cells = lines[row].rstrip("\n").split(",")
        cells[header.index(name)] = value
        changed = list(lines)
        changed[row] = ",".join(cells) + "\n"
        return "".join(changed)
    refused(with_cell(5, "q_w", "nan"), "line 6", "q_w = 'nan' is not a finite number")
    refused(with_cell(3, "i_2", "x"), "line 4", "i_2")
    refused(with_cell(7, "thrusters", "13"), "line 8", "thruster 13", "has 12")
    refused(with_cell(7, "thrusters", "2+"), "line 8", "thrusters = '2+'")
    refused(with_cell(9, "t_s", "-1"), "line 10", "back in time")
    refused("".join(lines[:4]) + "1,2\n", "line 5", "fields")
    refused("".join(lines[:4]) + "\n" + "".join(lines[4:]), "line 5 is empty")
    # Words the page would show are the trace's own words, nothing else.
    refused(with_cell(6, "mode", "<img src=x onerror=alert(1)>"), "line 7", "mode = '<img",
            "not one of rate_damping")
    refused(with_cell(6, "fdir", "ok<b>"), "line 7", "fdir = 'ok<b>'")
    refused(with_cell(6, "fdir", ""), "line 7", "fdir = ''")
    # Numbers a run cannot write.
    refused(with_cell(5, "w_x_deg_s", "1e308"), "line 6", "w_x_deg_s = 1e+308 is beyond")
    refused(with_cell(5, "q_w", "2"), "line 6", "not a unit quaternion")
    refused(with_cell(5, "sun_b_x", "0"), "line 6", "sun_b_x..sun_b_z is not a unit vector")
    refused(with_cell(5, "sun_fraction", "2"), "line 6", "sun_fraction = 2 is not allowed: 0..1")
    refused(with_cell(5, "lit", "2.5"), "line 6", "lit = 2.5")
    refused(with_cell(5, "lit", "-1"), "line 6", "lit = -1")
    refused(with_cell(7, "thrusters", "3+3"), "line 8", "increasing")
    refused(with_cell(7, "thrusters", "03"), "line 8", "thrusters = '03'")
    refused(with_cell(7, "moon_b_x", "1"), "line 8", "has 1 of moon_b_x..moon_radius_deg")
    # The thrusters of another configuration: that one has six (the trace fires up to 12).
    fired = max((max(int(k) for k in r["thrusters"].split("+")) for r in rows_of(trace)
                 if r["thrusters"] != "none"))
    assert fired > 6
    r = run("replay", "--trace", str(trace), "--out", str(tmp_path / "x.html"), "--set",
            "thrusters.custom=[[0,1,0, 0,0,1, 5,0.01,220], [0,-1,0, 0,0,1, 5,0.01,220],"
            "[0,0,1, 1,0,0, 5,0.01,220], [0,0,-1, 1,0,0, 5,0.01,220],"
            "[1,0,0, 0,1,0, 5,0.01,220], [-1,0,0, 0,1,0, 5,0.01,220]]", check=False)
    assert r.returncode == 2 and "the configuration has 6" in r.stderr, r.stderr
    # Blank lines at the end and a byte-order mark at the start are no rows.
    for text in ("".join(lines) + "\n\n", "\ufeff" + "".join(lines),
                 "".join(lines).replace("\n", "\r\n") + "\r\n"):
        ok = tmp_path / "ok.csv"
        ok.write_text(text)
        run("replay", "--trace", str(ok), "--out", str(tmp_path / "ok.html"))
    # The page never replaces its trace, nor a device.
    before = trace.read_bytes()
    r = run("replay", "--trace", str(trace), "--out", str(trace), check=False)
    assert r.returncode == 2 and "is the trace itself" in r.stderr, r.stderr
    assert trace.read_bytes() == before
    r = run("replay", "--trace", str(trace), "--out", "/dev/null", check=False)
    assert r.returncode == 2 and "character device" in r.stderr, r.stderr
    assert os.path.exists("/dev/null") and not os.path.isfile("/dev/null")
    # Missing files and options.
    r = run("replay", "--trace", str(tmp_path / "none.csv"), "--out", str(tmp_path / "y.html"),
            check=False)
    assert r.returncode == 2 and "none.csv" in r.stderr
    r = run("replay", "--trace", str(trace), "--out", str(tmp_path / "no" / "y.html"), check=False)
    assert r.returncode == 2
    r = run("replay", "--trace", str(trace), "--out", str(tmp_path / "z.html"), "--frames", "1",
            check=False)
    assert r.returncode == 2 and "--frames" in r.stderr
