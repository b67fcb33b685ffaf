"""The Python module's speed (docs/performance.md, "From Python"): medians, one run.

    PYTHONPATH=build/release/python python3 python/bench.py --cli build/release/bin/heliotrope

1. currents() on ROWS random directions;
2. recover() of their currents with the paper's and the model estimator;
3. campaign(CASES) against `heliotrope campaign --cases CASES`, alternated, the same threads:
   both compared by the summary's timing.wall_s, the time both spend running the cases
   (the CLI's process also starts, writes cases.csv and exits: its whole-process time is
   printed too, not compared).
"""

import argparse
import json
import os
import statistics
import subprocess
import tempfile
import time

import numpy as np

import heliotrope


def median_time(fn, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--cli", required=True, help="the heliotrope program")
    parser.add_argument("--rows", type=int, default=1_000_000)
    parser.add_argument("--cases", type=int, default=10_000)
    parser.add_argument("--threads", type=int, default=os.cpu_count())
    parser.add_argument("--repeats", type=int, default=3, help="campaign runs per side")
    args = parser.parse_args()

    rng = np.random.default_rng(1)
    sun = rng.normal(size=(args.rows, 3))
    t = median_time(lambda: heliotrope.currents(sun), 15)
    print(f"currents, {args.rows} random directions: {1e3 * t:.1f} ms "
          f"({1e9 * t / args.rows:.1f} ns per direction), median of 15 calls, {os.cpu_count()} cores")
    currents = heliotrope.currents(sun)
    for estimator in ("paper", "model"):
        t = median_time(lambda: heliotrope.recover(currents, estimator), 5)
        print(f"recover, {estimator} estimator, {args.rows} rows: {t:.3f} s "
              f"({1e9 * t / args.rows:.0f} ns per row), median of 5 calls")

    python_s, cli_s, cli_process_s = [], [], []
    for _ in range(args.repeats):
        result = heliotrope.campaign(args.cases, threads=args.threads)
        python_s.append(result["summary"]["timing"]["wall_s"])
        with tempfile.TemporaryDirectory() as out:
            start = time.perf_counter()
            subprocess.run([args.cli, "campaign", "--cases", str(args.cases), "--threads",
                            str(args.threads), "--out", out], check=True, capture_output=True)
            cli_process_s.append(time.perf_counter() - start)
            with open(os.path.join(out, "summary.json")) as f:
                cli_s.append(json.load(f)["timing"]["wall_s"])
    py, cli = statistics.median(python_s), statistics.median(cli_s)
    print(f"campaign, {args.cases} cases, {args.threads} threads, running the cases "
          f"(timing.wall_s), medians of {args.repeats} alternated: module {py:.2f} s, CLI "
          f"{cli:.2f} s: {py / cli:.3f} x; the CLI's whole process "
          f"{statistics.median(cli_process_s):.2f} s")


if __name__ == "__main__":
    main()
