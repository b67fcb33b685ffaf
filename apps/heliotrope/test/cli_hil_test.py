"""`heliotrope plant` and `heliotrope fsw` over the loopback (docs/hil.md).

A lockstep run is `heliotrope simulate`'s, summary and trace, byte for byte (the test turn, a
lunar orbit, a campaign's case with its ADC); packets damaged, repeated, out of order, late,
early or from a stranger are rejected and counted, never applied (the run stays the
simulation's); a command missing at the deadline fires nothing; a silent peer times out with
a message and the trace so far, and a flight software that does not fit the plant is told
so; SIGINT stops both sides with their outputs, and the flight software learns at once that
the plant stopped; the standard-library client in tools/hil flies the test turn.
"""

import json
import math
import os
import select
import signal
import socket
import struct
import subprocess
import sys
import threading
import time

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(ROOT, "tools", "hil"))
import fsw_client as wire  # noqa: E402

CLI = os.environ["HELIOTROPE_CLI"]
LUNAR = os.path.join(ROOT, "scenarios", "lunar_orbit.toml")


def start_plant(*args):
    """The plant on a free port: (process, port), once it listens."""
    p = subprocess.Popen([CLI, "plant", "--listen", "127.0.0.1:0", *args], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    line = p.stderr.readline()
    assert "listening on 127.0.0.1:" in line, line
    port = int(line.split("127.0.0.1:")[1].split()[0])
    return p, port


def finish(p, timeout=300):
    out, err = p.communicate(timeout=timeout)
    return p.returncode, out, err


def fsw(port, *args):
    return subprocess.Popen([CLI, "fsw", "--connect", f"127.0.0.1:{port}", "--json", *args],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def simulate(tmp_path, *args):
    out = subprocess.run([CLI, "simulate", "--json", "--out", str(tmp_path / "sim"), *args],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out), (tmp_path / "sim" / "trace.csv").read_bytes()


def expect_simulation(tmp_path, plant_out, *args):
    """plant --json's keys but "link" are simulate --json's, and its trace is simulate's."""
    got = json.loads(plant_out)
    link = got.pop("link")
    want, trace = simulate(tmp_path, *args)
    assert got == want
    assert (tmp_path / "plant" / "trace.csv").read_bytes() == trace
    return link


@pytest.mark.parametrize("args", [[], ["--config", LUNAR, "--set", "sim.time_limit_s=300"],
                                  ["--case", "3", "--seed", "7"]],
                         ids=["test_turn", "lunar_orbit", "campaign_case"])
def test_a_lockstep_run_is_the_simulation(tmp_path, args):
    plant, port = start_plant("--json", "--out", str(tmp_path / "plant"), *args)
    software = fsw(port, *args)
    status, out, err = finish(plant)
    assert status == 0, err
    fsw_status, fsw_out, fsw_err = finish(software)
    assert fsw_status == 0, fsw_err
    link = expect_simulation(tmp_path, out, *args)
    flown = json.loads(fsw_out)
    assert link["completed"] and flown["completed"]
    assert link["commands_applied"] == link["telemetry_sent"] == flown["commands_sent"]
    assert link["deadline_misses"] == 0 and sum(link["rejected"].values()) == 0
    assert flown["rejected_total"] == 0


def reseq(packet, sequence):
    """The packet with another sequence count (and its CRC again)."""
    body = bytearray(packet[:-2])
    body[2:4] = struct.pack(">H", 0xC000 | (sequence % wire.SEQUENCE_MODULUS))
    return bytes(body) + struct.pack(">H", wire.crc16(bytes(body)))


def patched(packet, offset, data):
    """The packet with `data` at `offset` and its CRC again."""
    body = bytearray(packet[:-2])
    body[offset:offset + len(data)] = data
    return bytes(body) + struct.pack(">H", wire.crc16(bytes(body)))


def command_cycle(packet):
    return struct.unpack_from(">I", packet, 6)[0]


class Proxy(threading.Thread):
    """Between the flight software and the plant: forwards every packet, renumbering the
    commands, and sends damaged, repeated, stale or foreign ones around chosen cycles.
    `drop` is a set of cycles whose commands it does not forward."""

    def __init__(self, plant_port, inject=True, drop=()):
        super().__init__(daemon=True)
        self.up = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.up.bind(("127.0.0.1", 0))
        self.port = self.up.getsockname()[1]
        self.down = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.down.connect(("127.0.0.1", plant_port))
        self.stranger = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.inject, self.drop = inject, set(drop)
        self.sequence = 1
        self.previous = None
        self.fsw = None

    def send(self, packet):
        self.down.send(reseq(packet, self.sequence))
        self.sequence += 1

    def command(self, packet):
        cycle = command_cycle(packet)
        if cycle == wire.HELLO_CYCLE:
            self.down.send(packet)
            return
        if cycle in self.drop:
            return
        if self.inject and cycle == 3:  # refused by the decoder: no sequence count used
            good = reseq(packet, self.sequence)
            self.down.send(good[:-1] + bytes([good[-1] ^ 0x01]))  # crc
            self.down.send(patched(good, 0, struct.pack(">H", 0x1000 | 0x0A2)))  # apid
            self.down.send(patched(good, 4, struct.pack(">H", wire.COMMAND_BYTES - 6)))  # length
            self.down.send(patched(good, 0, struct.pack(">H", 0x3000 | 0x0A1)))  # version 1
            self.down.send(good + b"\0")  # size
            self.down.send(patched(good, 24, struct.pack(">d", math.nan)))  # content
            self.stranger.sendto(good, ("127.0.0.1", self.down.getpeername()[1]))  # foreign
            self.send(patched(good, 24, struct.pack(">d", 0.25)))  # misfit: beyond the cycle
        if self.inject and cycle == 5:  # a gap: the count jumps, then goes on from there
            self.sequence += 3
            self.send(packet)
        if self.inject and cycle == 7:  # old: a count from before
            self.down.send(reseq(packet, self.sequence - 10))
        if self.inject and cycle == 8:  # late: the command of the cycle before, in sequence
            self.send(self.previous)
        if self.inject and cycle == 9:  # for a cycle not yet sent
            self.send(patched(packet, 6, struct.pack(">I", 1_000_000)))
        if self.inject and cycle == 10:  # for the next cycle, ahead of its telemetry
            self.send(patched(packet, 6, struct.pack(">I", 11)))
        self.send(packet)
        if self.inject and cycle == 6:  # the same packet again
            self.down.send(reseq(packet, self.sequence - 1))
        self.previous = packet

    def telemetry(self, packet):
        if self.inject and struct.unpack_from(">I", packet, 6)[0] == 4:
            self.up.sendto(packet[:-1] + bytes([packet[-1] ^ 0x80]), self.fsw)  # crc
            self.up.sendto(packet, self.fsw)
            self.up.sendto(packet, self.fsw)  # duplicate
        else:
            self.up.sendto(packet, self.fsw)
        return struct.unpack_from(">H", packet, 6 + 84)[0] & wire.STATUS_LAST

    def run(self):
        while True:
            ready, _, _ = select.select([self.up, self.down], [], [], 30.0)
            if not ready:
                return
            for s in ready:
                if s is self.up:
                    data, self.fsw = self.up.recvfrom(4096)
                    self.command(data)
                else:
                    if self.telemetry(self.down.recv(4096)):
                        return


def test_bad_packets_are_rejected_counted_and_never_applied(tmp_path):
    plant, port = start_plant("--json", "--out", str(tmp_path / "plant"))
    proxy = Proxy(port)
    proxy.start()
    software = fsw(proxy.port)
    status, out, err = finish(plant)
    assert status == 0, err
    fsw_status, fsw_out, fsw_err = finish(software)
    assert fsw_status == 0, fsw_err
    link = expect_simulation(tmp_path, out)  # nothing bad was applied
    assert link["rejected"] == {"size": 1, "header": 1, "apid": 1, "length": 1, "crc": 1,
                                "content": 1, "misfit": 1, "foreign": 1, "sequence_gap": 1,
                                "duplicate": 1, "old": 1, "late": 1, "unexpected_cycle": 2}
    flown = json.loads(fsw_out)
    assert flown["rejected"]["crc"] == 1 and flown["rejected"]["duplicate"] == 1
    assert flown["rejected_total"] == 2


def trace_rows(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
        return [dict(zip(header, line.strip().split(","))) for line in f]


def test_a_command_missing_at_the_deadline_fires_nothing(tmp_path):
    # 50 ms cycles with a 40 ms deadline: only the dropped commands miss it, also on a busy
    # machine.
    plant, port = start_plant("--mode", "realtime", "--speed", "2", "--deadline-ms", "40",
                              "--json", "--out", str(tmp_path / "plant"), "--set",
                              "sim.time_limit_s=4")
    proxy = Proxy(port, inject=False, drop=range(10, 15))
    proxy.start()
    software = fsw(proxy.port)
    status, out, err = finish(plant)
    assert status == 0, err
    assert finish(software)[0] == 0
    link = json.loads(out)["link"]
    assert link["deadline_misses"] == 5
    assert link["commands_applied"] == link["telemetry_sent"] - 5 == 36
    assert link["lateness_ms"]["max"] >= link["lateness_ms"]["p99"] >= link["lateness_ms"]["p50"] >= 0
    assert link["command_delay_ms"]["max"] <= link["deadline_ms"]  # none applied after it
    rows = trace_rows(tmp_path / "plant" / "trace.csv")
    assert len(rows) == 41
    for k in range(10, 15):  # no estimate known; no fuel used (a row's is that before its cycle)
        assert rows[k]["alpha_est_deg"] == ""
        assert rows[k + 1]["fuel_kg"] == rows[10]["fuel_kg"]
    assert float(rows[10]["fuel_kg"]) > 0.0
    assert rows[15]["alpha_est_deg"] != ""


def test_a_silent_flight_software_times_out_with_the_trace_so_far(tmp_path):
    plant, port = start_plant("--timeout", "1", "--json", "--out", str(tmp_path / "plant"))
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.connect(("127.0.0.1", port))
    sock.send(wire.hello())
    law = wire.SimpleLaw()
    for n in range(10):  # ten cycles answered, then silence
        _, t = wire.decode_telemetry(sock.recv(4096))
        sock.send(wire.encode_command(law.step(t), n + 1))
    status, out, err = finish(plant)
    assert status == 1
    assert "no command for cycle 10 (t = 1 s)" in err and "within 1 s (--timeout)" in err
    assert "trace.csv holds the cycles flown" in err
    link = json.loads(out)["link"]
    assert not link["completed"] and link["stopped"].startswith("no command for cycle 10")
    assert len(trace_rows(tmp_path / "plant" / "trace.csv")) == 10
    _, last = wire.decode_telemetry(sock.recv(4096))  # cycle 10's telemetry
    assert last["cycle"] == 10
    _, last = wire.decode_telemetry(sock.recv(4096))  # then the end
    assert last["status"] & wire.STATUS_LAST


def test_no_peer_is_a_clear_error_on_both_sides():
    plant, port = start_plant("--timeout", "0.5")
    status, _, err = finish(plant)
    assert status == 1 and "no flight software connected to 127.0.0.1:" in err
    free = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    free.bind(("127.0.0.1", 0))
    port = free.getsockname()[1]
    free.close()
    status, out, err = finish(fsw(port, "--timeout", "0.5"))
    assert status == 1 and f"no plant answered at 127.0.0.1:{port} within 0.5 s" in err
    assert json.loads(out)["completed"] is False


def test_sigint_stops_both_sides_with_their_outputs(tmp_path):
    plant, port = start_plant("--mode", "realtime", "--json", "--out", str(tmp_path / "plant"))
    software = fsw(port)
    time.sleep(1.5)
    software.send_signal(signal.SIGINT)
    fsw_status, fsw_out, _ = finish(software)
    assert fsw_status == 130
    flown = json.loads(fsw_out)
    assert flown["interrupted"] and flown["commands_sent"] >= 5
    time.sleep(0.3)  # the plant goes on, its commands missed
    plant.send_signal(signal.SIGINT)
    status, out, err = finish(plant)
    assert status == 130, err
    summary = json.loads(out)
    assert summary["link"]["stopped"] == "interrupted" and summary["link"]["deadline_misses"] >= 1
    rows = trace_rows(tmp_path / "plant" / "trace.csv")
    assert len(rows) == summary["link"]["telemetry_sent"] - 1 or \
        len(rows) == summary["link"]["telemetry_sent"]


def test_a_campaign_case_sends_its_adc_counts():
    plant, port = start_plant("--case", "3", "--timeout", "1")
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.connect(("127.0.0.1", port))
    sock.send(wire.hello())
    _, t = wire.decode_telemetry(sock.recv(4096))
    assert 10 <= t["adc_bits"] <= 14  # the default dispersion's ADC
    steps = 2 ** t["adc_bits"] - 1
    for current, count in zip(t["currents"], t["counts"]):  # I_max = 1 by default
        assert count == round(current * steps) and abs(current * steps - count) < 1e-6
    assert any(t["counts"])
    assert finish(plant)[0] == 1  # no command came


def test_only_an_exact_hello_opens_the_link():
    plant, port = start_plant("--timeout", "1")
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.connect(("127.0.0.1", port))
    sock.send(reseq(wire.hello(), 5))  # a hello's cycle, another count
    sock.send(wire.encode_command({"cycle": wire.HELLO_CYCLE, "on_time_s": [0.0] * 12}, 0))
    status, _, err = finish(plant)
    assert status == 1 and "no flight software connected" in err


def test_when_the_plant_stops_the_run_the_flight_software_says_so(tmp_path):
    # The flight software believes in 14 thrusters, the plant has 12: every command misfits.
    couples = [[[0.0, a, 0.0, 0.0, 0.0, b], [0.0, 0.0, a, b, 0.0, 0.0], [a, 0.0, 0.0, 0.0, b, 0.0]]
               for a, b in ((1.0, 1.0), (-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0))]
    custom = [t + [5.0, 0.02, 220.0] for group in zip(*couples) for t in group]
    custom += custom[:2]
    config = tmp_path / "fsw.toml"
    config.write_text(f"[thrusters]\ncustom = {custom}\n")
    plant, port = start_plant("--timeout", "1", "--json")
    software = fsw(port, "--config", str(config))
    status, out, err = finish(plant)
    assert status == 1
    assert "no command for cycle 0" in err and "are both sides given the same configuration" in err
    assert json.loads(out)["link"]["rejected"]["misfit"] >= 1
    fsw_status, fsw_out, fsw_err = finish(software)
    assert fsw_status == 1 and "the plant stopped the run before its end" in fsw_err
    assert json.loads(fsw_out)["plant_stopped"] is True


def test_a_port_in_use_is_a_usage_error():
    taken = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    taken.bind(("127.0.0.1", 0))
    port = taken.getsockname()[1]
    r = subprocess.run([CLI, "plant", "--listen", f"127.0.0.1:{port}"], capture_output=True,
                       text=True, timeout=60)
    taken.close()
    assert r.returncode == 2 and f"--listen 127.0.0.1:{port}: cannot listen there" in r.stderr


def test_sigint_to_the_plant_between_cycles_stops_the_flight_software_at_once():
    plant, port = start_plant("--mode", "realtime", "--json")
    software = fsw(port, "--timeout", "30")
    time.sleep(1.55)  # mostly asleep between cycles
    plant.send_signal(signal.SIGINT)
    status, out, _ = finish(plant)
    assert status == 130 and json.loads(out)["link"]["stopped"] == "interrupted"
    start = time.monotonic()
    fsw_status, fsw_out, fsw_err = finish(software)
    assert time.monotonic() - start < 5  # the last packet, not the 30 s timeout
    assert fsw_status == 1 and "the plant stopped the run before its end" in fsw_err
    flown = json.loads(fsw_out)
    assert flown["plant_stopped"] and flown["rejected_total"] == 0


def test_the_python_client_flies_the_test_turn(tmp_path):
    plant, port = start_plant("--json")
    sent, stopped = wire.fly("127.0.0.1", port, timeout_s=30)
    assert not stopped
    status, out, err = finish(plant)
    assert status == 0, err
    summary = json.loads(out)
    assert summary["success"] and summary["link"]["commands_applied"] == sent
    assert summary["final_pointing_err_deg"] < 2.0


@pytest.mark.parametrize("args,message", [
    (["plant", "--listen", "127.0.0.1"], "--listen '127.0.0.1' is not allowed: HOST:PORT"),
    (["plant", "--listen", "127.0.0.1:65536"], "the port is a number 0..65535"),
    (["plant", "--listen", "no.such.host.invalid:5000"], "no IPv4 address for host"),
    (["plant", "--listen", "127.0.0.1:0", "--speed", "0"], "--speed"),
    (["plant", "--listen", "127.0.0.1:0", "--mode", "fast"], "--mode"),
    (["plant", "--listen", "127.0.0.1:0", "--deadline-ms", "5"], "goes with --mode realtime"),
    (["plant", "--listen", "127.0.0.1:0", "--mode", "realtime", "--speed", "10", "--deadline-ms",
      "11"], "at most the cycle's wall-clock time, 10 ms"),
    (["plant", "--listen", "127.0.0.1:0", "--seed", "3"], "--seed goes with --case"),
    (["plant", "--listen", "127.0.0.1:0", "--speed", "3"], "--speed goes with --mode realtime"),
    (["fsw", "--connect", "127.0.0.1:0"], "needs the plant's port"),
    (["fsw"], "--connect is required: the plant's HOST:PORT"),
    (["plant"], "--listen is required"),
])
def test_usage_errors(args, message):
    r = subprocess.run([CLI, *args], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and message in r.stderr, r.stderr
