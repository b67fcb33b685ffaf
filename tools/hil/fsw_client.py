#!/usr/bin/env python3
"""A flight software of your own against `heliotrope plant`, in Python's standard library.

It speaks the bench's packets (docs/hil.md): CCSDS Space Packets over UDP, big-endian, a
CRC-16/CCITT-FALSE last. It connects with a hello, answers each telemetry packet with a
command, and stops at the plant's last packet. The law it flies is deliberately simple, a
starting point for yours, not heliotrope's:

  - the Sun from the four currents, scale-free: the differences of opposite faces give the
    components across the boresight, their sum the one along it;
  - a PD law on the angle between the Sun and the target direction (-Z in body axes) and on
    the gyro's rates; each axis's torque demand accumulates as an impulse that its couple
    fires once it reaches a minimum pulse (so that the average torque is the demand);
  - no Sun seen: the rates are damped (no search).

Its constants are those of the default configuration (scenarios/paper2019.toml): change
SPACECRAFT for another. Run the plant first:

    heliotrope plant --listen 127.0.0.1:5000 --json
    python3 tools/hil/fsw_client.py --connect 127.0.0.1:5000
"""

import argparse
import binascii
import math
import socket
import struct
import sys
import time

TELEMETRY_APID = 0x0A0
COMMAND_APID = 0x0A1
SEQUENCE_MODULUS = 1 << 14
HELLO_CYCLE = 0xFFFFFFFF
STATUS_GYRO_SAMPLED = 1 << 0
STATUS_LAST = 1 << 1
STATUS_STOPPED = 1 << 2  # with STATUS_LAST: the plant stopped the run before its end
MAX_THRUSTERS = 24
MAX_DETECTIONS = 8

TELEMETRY_PAYLOAD = struct.Struct(">IQ4d4I3dHBB")  # then the CRC
COMMAND_HEAD = struct.Struct(">IBBBBBbbBHI")
COMMAND_TIMES = struct.Struct(">24d")
COMMAND_SUN = struct.Struct(">3d")
DETECTION = struct.Struct(">BBBBd")
TELEMETRY_BYTES = 6 + TELEMETRY_PAYLOAD.size + 2  # 96
COMMAND_BYTES = 6 + COMMAND_HEAD.size + COMMAND_TIMES.size + COMMAND_SUN.size + \
    MAX_DETECTIONS * DETECTION.size + 2  # 338

# control::Mode and estimation::EstimateStatus as the command carries them.
MODE_RATE_DAMPING, MODE_TURN, MODE_HOLD = 0, 2, 3
STATUS_OK, STATUS_NO_SUN = 0, 1

# The default configuration's spacecraft (scenarios/paper2019.toml).
SPACECRAFT = {
    "beta_rad": math.atan(math.sqrt(6.0)),  # sensor.beta_deg
    "period_s": 0.1,  # control.period_s
    "inertia_kg_m2": (700.0, 650.0, 550.0),  # body.inertia_kg_m2 (diagonal)
    "couple_torque_n_m": 10.0,  # 2 x thrust_n x lever_arm_m
    "min_on_time_s": 0.02,  # thrusters.min_on_time_s
    "thrusters": 12,  # six couples: thruster 4a+0, 4a+1 give +torque about axis a; 4a+2, 4a+3 -
}


def crc16(data):
    """CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF): crc16(b"123456789") == 0x29B1."""
    return binascii.crc_hqx(data, 0xFFFF)


def packet(command, apid, sequence, payload):
    """A CCSDS Space Packet: the primary header, `payload`, and the CRC over both."""
    header = struct.pack(">HHH", (0x1000 if command else 0) | apid,
                         0xC000 | (sequence % SEQUENCE_MODULUS), len(payload) + 2 - 1)
    body = header + payload
    return body + struct.pack(">H", crc16(body))


def check_frame(data, size, command, apid):
    """The header's sequence count, or why the packet is refused (a string)."""
    if len(data) != size:
        return "size"
    ident, seq, length = struct.unpack_from(">HHH", data)
    if ident >> 13 != 0 or (ident >> 12) & 1 != int(command) or (ident >> 11) & 1 or \
            seq >> 14 != 0b11:
        return "header"
    if ident & 0x7FF != apid:
        return "apid"
    if length != size - 6 - 1:
        return "length"
    if struct.unpack_from(">H", data, size - 2)[0] != crc16(data[:-2]):
        return "crc"
    return seq & (SEQUENCE_MODULUS - 1)


def encode_telemetry(t, sequence):
    """t: dict with cycle, t_ns, currents (4), counts (4), rate_B_rad_s (3), status, adc_bits."""
    return packet(False, TELEMETRY_APID, sequence, TELEMETRY_PAYLOAD.pack(
        t["cycle"], t["t_ns"], *t["currents"], *t["counts"], *t["rate_B_rad_s"], t["status"],
        t["adc_bits"], 0))


def decode_telemetry(data):
    """(sequence, dict), or (fault, None)."""
    seq = check_frame(data, TELEMETRY_BYTES, False, TELEMETRY_APID)
    if isinstance(seq, str):
        return seq, None
    v = TELEMETRY_PAYLOAD.unpack_from(data, 6)
    return seq, {"cycle": v[0], "t_ns": v[1], "currents": v[2:6], "counts": v[6:10],
                 "rate_B_rad_s": v[10:13], "status": v[13], "adc_bits": v[14]}


def encode_command(c, sequence):
    """c: dict with cycle, on_time_s (list, one per thruster), and optionally closed, mode,
    commanded, status, lit, sun_S, fdir_flags, excluded_face, testing, detections
    [(component, index, isolated, detected_s)]."""
    on = list(c.get("on_time_s", []))
    detections = c.get("detections", [])
    head = COMMAND_HEAD.pack(c["cycle"], len(on), c.get("mode", 0), int(c.get("commanded", True)),
                             c.get("status", STATUS_NO_SUN), c.get("lit", 0),
                             c.get("excluded_face", -1), c.get("testing", -1), len(detections),
                             c.get("fdir_flags", 0), c.get("closed", 0))
    times = COMMAND_TIMES.pack(*(on + [0.0] * (MAX_THRUSTERS - len(on))))
    sun = COMMAND_SUN.pack(*c.get("sun_S", (1.0, 0.0, 0.0)))
    events = b"".join(DETECTION.pack(comp, index, int(iso), 0, t)
                      for comp, index, iso, t in detections)
    events += bytes(DETECTION.size * (MAX_DETECTIONS - len(detections)))
    return packet(True, COMMAND_APID, sequence, head + times + sun + events)


def hello():
    """The packet that opens the link: a command for no cycle, sequence count 0."""
    return encode_command({"cycle": HELLO_CYCLE, "commanded": False}, 0)


class SimpleLaw:
    """A PD law on the Sun's angle from the target and the gyro's rates (see the module)."""

    def __init__(self, spacecraft=SPACECRAFT, bandwidth_rad_s=0.1, max_rate_rad_s=0.01):
        self.s = spacecraft
        self.kp = bandwidth_rad_s ** 2
        self.kd = 2.0 * bandwidth_rad_s
        self.max_angle_rad = max_rate_rad_s * self.kd / self.kp
        self.impulse = [0.0, 0.0, 0.0]  # [N m s] demanded, not yet fired, per axis

    def sun_S(self, currents):
        """The Sun in the sensor frame (boresight +X; faces 1-4 towards +Z, -Z, +Y, -Y), or
        None when no face is lit."""
        i1, i2, i3, i4 = currents
        if max(currents) <= 0.0:
            return None
        b = self.s["beta_rad"]
        v = ((i1 + i2 + i3 + i4) / (4.0 * math.cos(b)), (i3 - i4) / (2.0 * math.sin(b)),
             (i1 - i2) / (2.0 * math.sin(b)))
        n = math.sqrt(sum(x * x for x in v))
        return tuple(x / n for x in v)

    def step(self, t):
        """The command (a dict for encode_command) answering telemetry `t`."""
        w = t["rate_B_rad_s"]
        s_S = self.sun_S(t["currents"])
        u = [-self.kd * w[k] for k in range(3)]  # [rad/s^2]
        mode = MODE_RATE_DAMPING
        if s_S is not None:
            s_B = (s_S[2], s_S[1], -s_S[0])  # the default mount: S +X is B -Z
            target = (0.0, 0.0, -1.0)
            axis = (target[1] * s_B[2] - target[2] * s_B[1],
                    target[2] * s_B[0] - target[0] * s_B[2],
                    target[0] * s_B[1] - target[1] * s_B[0])  # target x sun
            sin_angle = math.sqrt(sum(x * x for x in axis))
            angle = math.atan2(sin_angle, sum(a * b for a, b in zip(target, s_B)))
            if sin_angle > 0.0:
                angle = min(angle, self.max_angle_rad)
                u = [u[k] + self.kp * angle * axis[k] / sin_angle for k in range(3)]
            mode = MODE_HOLD if angle < math.radians(2.0) else MODE_TURN
        on = [0.0] * self.s["thrusters"]
        period, couple = self.s["period_s"], self.s["couple_torque_n_m"]
        for a in range(3):
            self.impulse[a] += self.s["inertia_kg_m2"][a] * u[a] * period
            on_time = min(period, abs(self.impulse[a]) / couple)
            if on_time < self.s["min_on_time_s"]:
                continue
            sign = 1.0 if self.impulse[a] > 0.0 else -1.0
            self.impulse[a] -= sign * on_time * couple
            first = 4 * a + (0 if sign > 0.0 else 2)
            on[first] = on[first + 1] = on_time
        return {"cycle": t["cycle"], "on_time_s": on, "mode": mode, "commanded": True,
                "status": STATUS_OK if s_S else STATUS_NO_SUN,
                "lit": sum(1 for i in t["currents"] if i > 0.0),
                "sun_S": s_S or (1.0, 0.0, 0.0)}


def fly(host, port, timeout_s=10.0, law=None):
    """Connects to the plant and flies `law` until its last packet; returns the count of
    commands sent and whether the plant stopped the run before its end. Raises TimeoutError
    when the plant stays silent for timeout_s."""
    law = law or SimpleLaw()
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.connect((host, port))
    sequence, sent, expected = 1, 0, None
    heard = time.monotonic()
    connected = False
    try:
        sock.send(hello())
        while True:
            sock.settimeout(0.2 if not connected else timeout_s)
            try:
                data = sock.recv(4096)
            except (socket.timeout, ConnectionRefusedError):
                if time.monotonic() - heard > timeout_s:
                    raise TimeoutError(f"no telemetry from {host}:{port} in {timeout_s} s")
                if not connected:
                    try:
                        sock.send(hello())
                    except ConnectionRefusedError:
                        pass
                continue
            seq, t = decode_telemetry(data)
            if t is None:
                print(f"rejected telemetry: {seq}", file=sys.stderr)
                continue
            if expected is not None and seq != expected:
                print(f"sequence {seq}, expected {expected}", file=sys.stderr)
            expected = (seq + 1) % SEQUENCE_MODULUS
            connected, heard = True, time.monotonic()
            if t["status"] & STATUS_LAST:
                return sent, bool(t["status"] & STATUS_STOPPED)
            sock.send(encode_command(law.step(t), sequence))
            sequence = (sequence + 1) % SEQUENCE_MODULUS
            sent += 1
    finally:
        sock.close()


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--connect", required=True, help="the plant's HOST:PORT")
    parser.add_argument("--timeout", type=float, default=10.0, help="[s] (default 10)")
    args = parser.parse_args()
    host, _, port = args.connect.rpartition(":")
    try:
        sent, stopped = fly(host, int(port), args.timeout)
    except (TimeoutError, KeyboardInterrupt) as e:
        print(f"fsw_client: stopped: {e or 'interrupted'}", file=sys.stderr)
        return 130 if isinstance(e, KeyboardInterrupt) else 1
    if stopped:
        print(f"fsw_client: {sent} commands sent; the plant stopped the run before its end",
              file=sys.stderr)
        return 1
    print(f"fsw_client: {sent} commands sent; the plant's run is over")
    return 0


if __name__ == "__main__":
    sys.exit(main())
