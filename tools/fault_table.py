#!/usr/bin/env python3
"""The fault table of docs/envelope.md from a sweep over fault classes with the fault
management on and off:

    heliotrope sweep --key dispersion.fault_kinds=cell:dead,...,gyro:noisy \\
        --key fdir.enabled=true,false --set dispersion.fault_probability=1 \\
        --cases 1000 --threads 2 --out faults
    /usr/bin/python3 tools/fault_table.py faults

prints one Markdown row per fault class: success with the fault management off and on (all
cases, then only the cases whose fault began before the run ended: a run stops at success,
so a fault drawn later never acts), the detections and isolations of the faulty part and the
median delay from the fault's start (fault management on), and the fuel medians. Standard
library only; reads DIR/sweep.json, each point's summary.json and cases.csv.
"""
import csv
import json
import os
import statistics
import sys


def fault_start_s(text):
    """cases.csv's `fault` ("cell2:stuck@35.2") -> 35.2; None for "none"."""
    return float(text.split("@")[1]) if "@" in text else None


def percent(k, n):
    return "—" if n == 0 else f"{100.0 * k / n:.1f}% ({k:,})"


def main(folder):
    sweep = json.load(open(os.path.join(folder, "sweep.json")))
    points = {}
    for p in sweep["points"]:
        values = p["values"]
        kind, on = values["dispersion.fault_kinds"], values["fdir.enabled"] == "true"
        path = os.path.join(folder, p["folder"])
        rows = list(csv.DictReader(open(os.path.join(path, "cases.csv"))))
        summary = json.load(open(os.path.join(path, "summary.json")))
        points[(kind, on)] = (rows, summary["by_fault"][kind])
    kinds = list(dict.fromkeys(k for k, _ in points))
    print("| fault class | success, FDIR off | success, FDIR on | fault began | "
          "of those, success off | on | detected | isolated | median delay [s] | "
          "fuel median off / on [kg] |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    total = {"n": 0, "off": 0, "on": 0, "began": 0, "began_off": 0, "began_on": 0}
    for kind in kinds:
        (off_rows, off), (on_rows, on) = points[(kind, False)], points[(kind, True)]
        n = len(on_rows)
        by_case_off = {r["case"]: r for r in off_rows}
        began = [r for r in on_rows if fault_start_s(r["fault"]) < float(r["sim_time_s"])]
        # A case whose fault began with the management on: the same case (same seed) off.
        began_off = [by_case_off[r["case"]] for r in began]
        s_on = sum(r["success"] == "true" for r in on_rows)
        s_off = sum(r["success"] == "true" for r in off_rows)
        b_on = sum(r["success"] == "true" for r in began)
        b_off = sum(r["success"] == "true" for r in began_off)
        delay = on["detection_delay_s"]
        fuel_off = statistics.median(float(r["fuel_kg"]) for r in off_rows)
        fuel_on = statistics.median(float(r["fuel_kg"]) for r in on_rows)
        delay_text = f"{delay['median']:.1f}" if delay["count"] else "—"
        print(f"| `{kind}` | {percent(s_off, n)} | {percent(s_on, n)} | {len(began):,} | "
              f"{percent(b_off, len(began))} | {percent(b_on, len(began))} | {on['detected']:,} | "
              f"{on['isolated']:,} | {delay_text} | {fuel_off:.3f} / {fuel_on:.3f} |")
        for key, value in (("n", n), ("off", s_off), ("on", s_on), ("began", len(began)),
                           ("began_off", b_off), ("began_on", b_on)):
            total[key] += value
    print(f"| all | {percent(total['off'], total['n'])} | {percent(total['on'], total['n'])} | "
          f"{total['began']:,} | {percent(total['began_off'], total['began'])} | "
          f"{percent(total['began_on'], total['began'])} | | | | |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: fault_table.py SWEEP_FOLDER (a sweep over dispersion.fault_kinds and "
                 "fdir.enabled)")
    main(sys.argv[1])
