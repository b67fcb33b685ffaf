#!/usr/bin/env python3
"""Writes the committed seed corpus of the fuzz targets (fuzz/corpus/*): a handful of
inputs each, from real runs of the heliotrope command, so that fuzzing starts inside the
valid region. Run from the repository root after a release build:
    /usr/bin/python3 tools/fuzz_seeds.py build/release/bin/heliotrope
"""
import json
import os
import struct
import subprocess
import sys

cli = sys.argv[1] if len(sys.argv) > 1 else "build/release/bin/heliotrope"
root = "fuzz/corpus"


def write(folder, name, data):
    os.makedirs(os.path.join(root, folder), exist_ok=True)
    with open(os.path.join(root, folder, name), "wb") as f:
        f.write(data)


# estimators: byte 0 = 4 (raw doubles, the default sensor), four currents, a gyro rate.
for alpha, phi in [(0, 0), (30, 10), (55, 45), (60, 0), (65, 20), (72, 80), (80, 30),
                   (85, 30), (89.9, 10), (95, 0)]:
    out = subprocess.run([cli, "currents", "--alpha", str(alpha), "--phi", str(phi), "--json"],
                         check=True, capture_output=True, text=True).stdout
    currents = json.loads(out)["currents"]
    rate = (0.001, -0.002, 0.0005)
    write("estimators", f"alpha{alpha}_phi{phi}", bytes([4]) + struct.pack("<7d", *currents, *rate))
write("estimators", "bad_values", bytes([4]) + struct.pack("<7d", float("nan"), -0.1, 1.5, float("inf"), 0, 0, 0))
write("estimators", "scaled", bytes([1]) + bytes(range(1, 57)))

# config: the default document, a few --set lines after a NUL.
default = subprocess.run([cli, "config"], check=True, capture_output=True).stdout
write("config", "default.toml", default)
write("config", "sets", b"[sensor]\nbeta_deg = 60\n\0control.period_s=0.2\nestimator.name=model\n"
      b"initial.attitude=[1,0,0,0]\ndispersion.adc_bits_min=0\ndispersion.adc_bits_max=0\n")
write("config", "custom_thrusters",
      b"[thrusters]\ncustom = [[1,0,0, 0,1,0, 5,0.02,220],[1,0,0, 0,-1,0, 5,0.02,220],"
      b"[0,1,0, 0,0,1, 5,0.02,220],[0,1,0, 0,0,-1, 5,0.02,220],[0,0,1, 1,0,0, 5,0.02,220],"
      b"[0,0,1, -1,0,0, 5,0.02,220]]\n")
write("config", "bad", b"[sensor]\nbeta_deg = nan\nunknown = 1\n[nope]\n")
# Hostile shapes, written short: "\x01N\x01TEXT\x01" is TEXT N times (fuzz/config_fuzz.cc).
write("config", "deep_key", b"\x0150000\x01a.\x01a = 1\n")
write("config", "deep_table", b"[sensor]\n[[\x0150000\x01a.\x01a]]\n")
write("config", "deep_array", b"[sensor]\nbeta_deg = \x01100000\x01[\x01\x01100000\x01]\x01\n")
write("config", "deep_inline", b"a = \x01100000\x01{b=\x011\x01100000\x01}\x01\n")
write("config", "deep_multiline", b"a = [\n\x011000\x01[ # c\n\x01\x011000\x01],\n\x01]\n")
write("config", "at_the_limits", b"\x0115\x01a.\x01a = 1\n[sensor]\nbeta_deg = "
      b"\x0116\x01[\x01\x0116\x01]\x01\n")
write("config", "strings", b"# [[[[ a.a.a\n[estimator]\nname = \"\"\"\n[[[[\na.a.a.a = 1\n\"\"\"\"\"\n"
      b"[control]\nenabled = '[[[[' # a.a.a\n")
write("config", "set_deep", b"\0sensor.beta_deg=\x01100000\x01[\x01\x01100000\x01]\x01\n"
      b"sensor.beta_deg={\x0150000\x01a.\x01a=1}\nsensor.beta_deg=1\n\x0150000\x01a.\x01a=1")
write("config", "out_of_range", b"[sensor]\nbeta_deg = 1e400\n\0campaign.cases=99999999999999999999\n"
      b"sensor.i_max=-1e400\ncampaign.seed=010\ninitial.rate_deg_s=[1,2\n")
write("config", "long_values", b"\0estimator.name=\x01100000\x01x\x01\nsensor.\x01100000\x01x\x01=1\n")

# cases_csv: a real campaign's files (some cases failing internally), and a cut one.
tmp = "/tmp/heliotrope_fuzz_seeds"
subprocess.run(["rm", "-rf", tmp], check=True)
subprocess.run([cli, "campaign", "--cases", "6", "--seed", "1", "--out", tmp, "--set",
                "dispersion.thruster_misalignment_sigma_deg=20"], check=True,
               capture_output=True)
cases = open(os.path.join(tmp, "cases.csv"), "rb").read()
failures_path = os.path.join(tmp, "failures.csv")
failures = open(failures_path, "rb").read() if os.path.exists(failures_path) else b""
write("cases_csv", "campaign", cases + b"\0" + failures)
write("cases_csv", "cut", cases[: len(cases) * 2 // 3])
write("cases_csv", "header_only", cases.split(b"\n")[0] + b"\n")

# hil_packets: CCSDS packets built here with the layout of docs/hil.md (big-endian, a
# CRC-16/CCITT-FALSE last, which binascii.crc_hqx with 0xFFFF computes), and damaged ones.
import binascii


def packet(command, apid, sequence, payload):
    header = struct.pack(">HHH", (0x1000 if command else 0) | apid, 0xC000 | sequence,
                         len(payload) + 2 - 1)
    body = header + payload
    return body + struct.pack(">H", binascii.crc_hqx(body, 0xFFFF))


telemetry = packet(False, 0x0A0, 7, struct.pack(">Iq4d4I3dHBB", 1234, 123_400_000_000,
                                                0.31, 0.0, 0.25, 1.0, 1269, 0, 1024, 4095,
                                                1e-3, -2e-3, 0.0, 1, 12, 0))
def command_payload(thrusters, on_times, detections=()):
    """cycle, thrusters, mode, commanded, status, lit, excluded face, testing, detections,
    FDIR flags, closed valves, 24 on-times, the estimate, 8 detections."""
    head = struct.pack(">IBBBBBbbBHI", 1234, thrusters, 2, 1, 0, 3, -1, -1, len(detections), 0, 0)
    times = struct.pack(">24d", *on_times, *([0.0] * (24 - len(on_times))))
    sun = struct.pack(">3d", 0.6, 0.8, 0.0)
    events = b"".join(struct.pack(">BBBBd", *d, ) for d in detections)
    events += bytes(12 * (8 - len(detections)))
    return head + times + sun + events


command = packet(True, 0x0A1, 7, command_payload(12, [0.1, 0, 0, 0, 0, 0.0375],
                                                 [(0, 2, 1, 0, 35.3)]))
write("hil_packets", "telemetry", telemetry)
write("hil_packets", "command", command)
write("hil_packets", "telemetry_bad_crc", telemetry[:-1] + bytes([telemetry[-1] ^ 1]))
write("hil_packets", "command_short", command[:100])
write("hil_packets", "command_nan", packet(True, 0x0A1, 0, command_payload(1, [float("nan")])))
