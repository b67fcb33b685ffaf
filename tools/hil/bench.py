#!/usr/bin/env python3
"""The bench's speed (docs/performance.md, "On a bench"): `heliotrope plant` with
`heliotrope fsw` over the loopback.

  - lockstep: cycles per second, as the plant measures them from its first cycle to its last
    (the plant's --json, link.cycles_per_s), the median of --repeats runs of --cycles cycles;
  - real time at each --speed: the cycles' lateness (telemetry sent after the cycle's
    wall-clock time: p50, p99, max) and the deadline misses, for --realtime-s wall seconds.

    python3 tools/hil/bench.py --cli build/release/bin/heliotrope
"""

import argparse
import json
import statistics
import subprocess


def run(cli, plant_args):
    plant = subprocess.Popen([cli, "plant", "--listen", "127.0.0.1:0", "--json", *plant_args],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    line = plant.stderr.readline()
    port = line.split("127.0.0.1:")[1].split()[0]
    fsw = subprocess.Popen([cli, "fsw", "--connect", f"127.0.0.1:{port}"],
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    out, err = plant.communicate(timeout=3600)
    fsw.communicate(timeout=60)
    if plant.returncode != 0:
        raise SystemExit(f"plant failed: {err}")
    return json.loads(out)["link"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cli", default="heliotrope")
    parser.add_argument("--cycles", type=int, default=20000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--speeds", default="1,10")
    parser.add_argument("--realtime-s", type=float, default=30.0)
    args = parser.parse_args()
    # The test turn held to the end (no stop at success), for exactly --cycles cycles.
    hold = ["--set", "sim.stop_at_success=false"]
    lockstep = [run(args.cli, [*hold, "--set", f"sim.time_limit_s={(args.cycles - 1) / 10}"])
                for _ in range(args.repeats)]
    rates = [link["cycles_per_s"] for link in lockstep]
    delays = [link["command_delay_ms"]["p50"] for link in lockstep]
    print(f"lockstep, {args.cycles} cycles x {args.repeats}: median {statistics.median(rates):.0f} "
          f"cycles/s (runs: {', '.join(f'{r:.0f}' for r in rates)}); "
          f"median command delay p50 {statistics.median(delays) * 1e3:.0f} us")
    for speed in (float(s) for s in args.speeds.split(",")):
        link = run(args.cli, ["--mode", "realtime", "--speed", f"{speed:g}", *hold, "--set",
                              f"sim.time_limit_s={args.realtime_s * speed:g}"])
        late = link["lateness_ms"]
        print(f"realtime --speed {speed:g}, {link['telemetry_sent']} cycles: lateness p50 "
              f"{late['p50']:.3f} ms, p99 {late['p99']:.3f} ms, max {late['max']:.3f} ms; "
              f"{link['deadline_misses']} deadline misses (deadline {link['deadline_ms']:g} ms)")


if __name__ == "__main__":
    main()
