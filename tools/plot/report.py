#!/usr/bin/env python3
"""Draws the heliotrope report from what `heliotrope report` wrote into a folder.

Usage: report.py DIR
       report.py --check     exits 0 once matplotlib is loaded (heliotrope report runs this
                             before its work, so that a missing matplotlib stops it early)

Reads only the CSV and JSON files the C++ wrote (characteristic.csv, errmap_*.csv,
turn_*/trace.csv, campaign/cases.csv, campaign/summary.json, manifest.json); computes no
number of its own beyond what drawing needs (histogram bins). Writes each figure as PNG and
SVG, and a self-contained report.html with the figures embedded, the summary tables, the
parameters used, and under each figure the command that made its data.
"""

import base64
import csv
import html
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def column(rows, key):
    return [float(r[key]) if r[key] != "" else float("nan") for r in rows]


def save(fig, out, name):
    fig.tight_layout()
    fig.savefig(os.path.join(out, name + ".png"), dpi=110)
    fig.savefig(os.path.join(out, name + ".svg"))
    plt.close(fig)


def characteristic(out):
    rows = read_csv(os.path.join(out, "characteristic.csv"))
    alpha = column(rows, "alpha_deg")
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(alpha, column(rows, "k_cos_eps1"), color="C0")
    ax.set(xlabel="signed off-boresight angle α [deg] (Sun in the XZ plane)", ylabel="K·cos ε₁  [i₁ / I_max]",
           title="Fig. 4: face 1's illumination K·cos ε₁", xlim=(-90, 90))
    ax.grid(alpha=0.3)
    save(fig, out, "fig4")
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(alpha, column(rows, "i1_minus_i2"), color="C1")
    ax.axhline(0, color="k", lw=0.5)
    ax.axvline(0, color="k", lw=0.5)
    ax.set(xlabel="signed off-boresight angle α [deg]", ylabel="(i₁ − i₂) / I_max",
           title="Fig. 5: the characteristic i₁ − i₂ (odd in α)", xlim=(-90, 90))
    ax.grid(alpha=0.3)
    save(fig, out, "fig5")


def estimators(out):
    """The estimators of the error maps and of the test turns, as manifest.json lists them."""
    with open(os.path.join(out, "manifest.json")) as f:
        return json.load(f)["estimators"]


def error_maps(out):
    names = estimators(out)["error_maps"]
    maps = {e: read_csv(os.path.join(out, f"errmap_{e}.csv")) for e in names}
    for name, key, what in [("fig6", "max_alpha_err_deg", "α"), ("fig7", "max_phi_err_deg", "φ")]:
        fig, ax = plt.subplots(figsize=(7, 4))
        for e in names:
            ax.plot(column(maps[e], "alpha_deg"), column(maps[e], key), label=e)
        ax.set(xlabel="true off-boresight angle α [deg]", ylabel=f"largest |{what} error| over φ [deg]",
               title=f"Fig. {name[3:]}: largest recovery error in {what}, per estimator")
        ax.legend()
        ax.grid(alpha=0.3)
        save(fig, out, name)


def turns(out):
    first, second = estimators(out)["turns"]  # the paper's estimator, then the default
    traces = {e: read_csv(os.path.join(out, f"turn_{e}", "trace.csv")) for e in (first, second)}
    for name, true_key, est_key, what in [("fig9", "alpha_true_deg", "alpha_est_deg", "α"),
                                          ("fig10", "phi_true_deg", "phi_est_deg", "φ")]:
        fig, ax = plt.subplots(figsize=(7, 4))
        t = column(traces[first], "t_s")
        ax.plot(t, column(traces[first], true_key), color="k", label=f"true {what}")
        ax.plot(t, column(traces[first], est_key), color="C3", ls="--", label=f"recovered {what}, {first}")
        tt = column(traces[second], "t_s")
        ax.plot(tt, column(traces[second], est_key), color="C2", ls=":", label=f"recovered {what}, {second}")
        ax.set(xlabel="time t [s]", ylabel=f"{what} [deg]",
               title=f"Fig. {name[3:]}: true and recovered {what} during the turn to the Sun")
        ax.legend()
        ax.grid(alpha=0.3)
        save(fig, out, name)
    fig, ax = plt.subplots(figsize=(7, 4))
    rows = traces[first]
    t = column(rows, "t_s")
    for key, label in [("sun_b_x", "X"), ("sun_b_y", "Y"), ("sun_b_z", "Z")]:
        ax.plot(t, column(rows, key), label=f"Sun in body frame, {label}")
    ax.set(xlabel="time t [s]", ylabel="component of the unit Sun vector [-]",
           title="Fig. 11: the Sun vector in the body frame (target (0, 0, −1))", ylim=(-1.05, 1.05))
    ax.legend()
    ax.grid(alpha=0.3)
    save(fig, out, "fig11")


def campaign(out):
    rows = read_csv(os.path.join(out, "campaign", "cases.csv"))
    ok = [r for r in rows if r["success"] == "true"]
    fig, ax = plt.subplots(figsize=(7, 4))
    for flag, label in [("true", "Sun in view at start"), ("false", "Sun not in view")]:
        ax.hist([float(r["acquisition_time_s"]) for r in ok if r["sun_in_view_at_start"] == flag], bins=50,
                alpha=0.6, label=label)
    ax.set(xlabel="acquisition time [s]", ylabel="cases", title=f"Acquisition time, {len(rows)} cases")
    ax.legend()
    save(fig, out, "campaign_time")
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.hist([1000.0 * float(r["fuel_kg"]) for r in rows], bins=50, color="C4")
    ax.set(xlabel="fuel [g]", ylabel="cases", title=f"Fuel per case, {len(rows)} cases")
    save(fig, out, "campaign_fuel")
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.scatter([float(r["initial_alpha_deg"]) for r in ok], [float(r["acquisition_time_s"]) for r in ok], s=3,
               alpha=0.4)
    ax.axvline(90, color="k", lw=0.5)
    ax.set(xlabel="initial off-boresight angle of the Sun α₀ [deg] (> 90°: out of view)",
           ylabel="acquisition time [s]", title="Acquisition time against the initial Sun angle")
    ax.grid(alpha=0.3)
    save(fig, out, "campaign_time_vs_alpha")
    summary = json.load(open(os.path.join(out, "campaign", "summary.json")))
    fig, ax = plt.subplots(figsize=(7, 3.5))
    groups = [("all", "all cases"), ("sun_in_view_at_start", "Sun in view"), ("sun_not_in_view_at_start", "not in view")]
    for k, (key, label) in enumerate(groups):
        g = summary[key]
        rate, (low, high) = 100.0 * g["success_rate"], g["wilson95"]
        ax.errorbar([k], [rate], yerr=[[max(0.0, rate - 100.0 * low)], [max(0.0, 100.0 * high - rate)]], fmt="o",
                    capsize=6)
    ax.set_xticks(range(len(groups)), [g[1] for g in groups])
    ax.set(ylabel="success rate [%]", title="Success rate with its Wilson 95% interval")
    ax.grid(alpha=0.3)
    save(fig, out, "campaign_success")
    return summary


def number(value):
    """A number as summary.json has it (Python's repr is the shortest round-trip form too)."""
    return html.escape(repr(value) if isinstance(value, float) else str(value))


def report(out, summary):
    manifest = json.load(open(os.path.join(out, "manifest.json")))
    captions = {
        "fig4": "Fig. 4 — K·cos ε₁ with the Sun in the sensor's XZ plane",
        "fig5": "Fig. 5 — the characteristic i₁ − i₂",
        "fig6": "Fig. 6 — largest α recovery error over azimuth, per estimator",
        "fig7": "Fig. 7 — largest φ recovery error over azimuth, per estimator",
        "fig9": "Fig. 9 — true and recovered α during the test turn",
        "fig10": "Fig. 10 — true and recovered φ during the test turn",
        "fig11": "Fig. 11 — the Sun vector in the body frame during the test turn",
        "campaign_time": "Campaign — acquisition time",
        "campaign_fuel": "Campaign — fuel",
        "campaign_time_vs_alpha": "Campaign — acquisition time against the initial Sun angle",
        "campaign_success": "Campaign — success rate",
    }
    parts = ["<!DOCTYPE html><html><head><meta charset='utf-8'><title>heliotrope report</title>",
             "<style>body{font-family:sans-serif;max-width:960px;margin:auto}td,th{padding:2px 8px;"
             "border-bottom:1px solid #ddd;text-align:right}td.k{text-align:left}code{background:#f4f4f4}</style>",
             "</head><body><h1>heliotrope report</h1>",
             f"<p>Made by <code>{html.escape(manifest['command'])}</code>.</p>",
             "<h2>Campaign summary</h2><table><tr><th></th><th>cases</th><th>successes</th><th>rate</th>"
             "<th>Wilson 95% low</th><th>high</th><th>time median [s]</th><th>p95</th><th>p99</th><th>max</th>"
             "<th>fuel median [kg]</th><th>p99</th><th>max</th></tr>"]
    for key, label in [("all", "all"), ("sun_in_view_at_start", "Sun in view at start"),
                       ("sun_not_in_view_at_start", "Sun not in view")]:
        g = summary[key]
        t, f = g["acquisition_time_s"], g["fuel_kg"]
        cells = [g["trials"], g["successes"], g["success_rate"], g["wilson95"][0], g["wilson95"][1], t["median"],
                 t["p95"], t["p99"], t["max"], f["median"], f["p99"], f["max"]]
        parts.append(f"<tr><td class='k'>{label}</td>" + "".join(f"<td class='num'>{number(c)}</td>" for c in cells)
                     + "</tr>")
    parts.append("</table><h3>Worst cases</h3><table><tr><th>case</th><th>acquisition [s]</th><th>fuel [kg]</th>"
                 "<th>rerun</th></tr>")
    for w in summary["worst"]:
        acq = "—" if w["acquisition_time_s"] is None else f"<span class='num'>{number(w['acquisition_time_s'])}</span>"
        parts.append(f"<tr><td class='num'>{w['case']}</td><td>{acq}</td><td class='num'>{number(w['fuel_kg'])}</td>"
                     f"<td class='k'><code>{html.escape(w['command'])}</code></td></tr>")
    parts.append("</table>")
    for name, caption in captions.items():
        with open(os.path.join(out, name + ".png"), "rb") as f:
            data = base64.b64encode(f.read()).decode()
        parts.append(f"<h2>{html.escape(caption)}</h2><img alt='{name}' style='max-width:100%' "
                     f"src='data:image/png;base64,{data}'><p>Data: <code>{html.escape(manifest['figures'][name])}"
                     f"</code> (figure: {name}.png, {name}.svg)</p>")
    parts.append("<h2>Parameters</h2><table><tr><th class='k'>key</th><th class='k'>value</th>"
                 "<th class='k'>from</th></tr>")
    for key, value, origin in manifest["parameters"]:
        parts.append(f"<tr><td class='k'>{html.escape(key)}</td><td class='k'>{html.escape(value)}</td>"
                     f"<td class='k'>{html.escape(origin)}</td></tr>")
    parts.append("</table></body></html>\n")
    with open(os.path.join(out, "report.html"), "w") as f:
        f.write("".join(parts))


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: report.py DIR | --check")
    if sys.argv[1] == "--check":
        return  # matplotlib is loaded: the imports above passed
    out = sys.argv[1]
    characteristic(out)
    error_maps(out)
    turns(out)
    summary = campaign(out)
    report(out, summary)


if __name__ == "__main__":
    main()
