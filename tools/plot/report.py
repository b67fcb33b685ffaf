#!/usr/bin/env python3
"""Draws the heliotrope report from what `heliotrope report` wrote into a folder.

Usage: report.py DIR
       report.py --check     exits 0 once matplotlib is loaded (heliotrope report runs this
                             before its work, so that a missing matplotlib stops it early)

Reads only the CSV and JSON files the C++ wrote (characteristic.csv, errmap_*.csv,
turn_*/trace.csv, campaign/cases.csv, campaign/summary.json, albedo_orbit.csv (with an orbit
and albedo), envelope_N.csv and .json (with `report --sweep`), manifest.json, whose "paper_figures" holds the paper's figures beside
this run's); computes no
number of its own beyond what drawing needs (histogram bins) and the rounding of the numbers
it shows (each keeps its exact value beside it). Writes each figure as PNG and
SVG, and a self-contained report.html with the figures embedded, the summary tables, the
parameters used, and under each figure the command that made its data.
"""

import base64
import csv
import html
import json
import math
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


def campaign_time_vs_phase(out):
    """With an orbit: acquisition time against the orbit phase drawn (cases.csv) and against the
    place at the start, from orbit midnight (campaign_phase.csv); eclipse at start or not."""
    rows = read_csv(os.path.join(out, "campaign", "cases.csv"))
    phase = {r["case"]: r["phase_from_midnight_deg"] for r in read_csv(os.path.join(out, "campaign_phase.csv"))}
    for r in rows:
        r["phase_from_midnight_deg"] = phase[r["case"]]
    groups = [([r for r in rows if r["success"] == "true" and r["eclipse_at_start"] == "false"],
               dict(s=4, alpha=0.5, color="C1", marker="o"), "sunlit at start"),
              ([r for r in rows if r["success"] == "true" and r["eclipse_at_start"] == "true"],
               dict(s=4, alpha=0.5, color="C0", marker="o"), "eclipse at start")]
    failed = [r for r in rows if r["success"] != "true"]
    fig, axes = plt.subplots(2, 1, figsize=(7, 7.4))
    panels = [("orbit_phase_deg", (0, 360), range(0, 361, 45),
               "drawn orbit phase: true anomaly at orbit.epoch_utc [deg] (cases.csv orbit_phase_deg)"),
              ("phase_from_midnight_deg", (-180, 180), range(-180, 181, 45),
               "place at the run's start: angle from orbit midnight, + ahead [deg] (campaign_phase.csv)")]
    for ax, (key, xlim, ticks, xlabel) in zip(axes, panels):
        for cases, style, label in groups:
            ax.scatter(column(cases, key), column(cases, "acquisition_time_s"), label=f"{label} ({len(cases):,})",
                       **style)
        if failed:  # no acquisition: shown at the run's end
            ax.scatter(column(failed, key), column(failed, "sim_time_s"), s=14, marker="x", color="C3",
                       label=f"failure, at its run's end ({len(failed):,})")
        ax.set(xlabel=xlabel, ylabel="acquisition time [s]", xlim=xlim, yscale="log")
        ax.set_ylim(1.0, 2.0e4)  # room below for the legend
        ax.set_xticks(list(ticks))
        ax.grid(alpha=0.3, which="both")
    axes[0].set_title(f"Acquisition time (from the Sun first visible) against the orbit phase, {len(rows):,} cases",
                      fontsize=10)
    axes[0].legend(loc="lower center", ncol=3, fontsize=8, markerscale=2)
    save(fig, out, "campaign_time_vs_phase")


MODES = ["rate_damping", "search", "turn", "hold", "wait"]


def turn_eclipse(out, manifest):
    """With an orbit: the chosen case's turn through an eclipse, mode, fuel and Sun fraction."""
    rows = read_csv(os.path.join(out, "turn_eclipse", "trace.csv"))
    turn = manifest["eclipse_turn"]
    t = column(rows, "t_s")
    fig, (mode_ax, fuel_ax, sun_ax) = plt.subplots(3, 1, figsize=(7, 6.4), sharex=True,
                                                    gridspec_kw={"height_ratios": [1.2, 1, 1]})
    mode_ax.step(t, [MODES.index(r["mode"]) for r in rows], where="post", color="C0")
    mode_ax.set_yticks(range(len(MODES)), MODES)
    visible = turn["sun_first_visible_s"]
    window = visible + turn["acquisition_time_s"]  # acquisition time counts from the Sun first visible
    mode_ax.set(ylabel="mode", ylim=(-0.5, len(MODES) - 0.5),
                title=f"Case {turn['case']}, in the dark at the start: the Sun first visible at {visible:,.1f} s,\n"
                      f"acquired {turn['acquisition_time_s']:,.1f} s later")
    mode_ax.title.set_fontsize(10)
    fuel_ax.plot(t, [1000.0 * x for x in column(rows, "fuel_kg")], color="C4")
    fuel_ax.set(ylabel="fuel used [g]", ylim=(0, None))
    sun_ax.plot(t, column(rows, "sun_fraction"), color="C1")
    sun_ax.set(xlabel="time t [s]", ylabel="visible Sun fraction [-]", ylim=(-0.05, 1.05))
    for ax in (mode_ax, fuel_ax, sun_ax):
        ax.axvline(visible, color="C1", lw=0.8, ls=":", label="the Sun first visible")
        ax.axvline(window, color="k", lw=0.8, ls="--", label="the success window starts")
        ax.grid(alpha=0.3)
    sun_ax.legend(loc="center left", fontsize=8)
    save(fig, out, "turn_eclipse")


def albedo_orbit(out, manifest):
    """With albedo on a circular orbit: the reflected light on each face over one orbit in hold
    and in the worst attitude, and each estimator's Sun-direction error in hold."""
    rows = read_csv(os.path.join(out, "albedo_orbit.csv"))
    t = [x / 60.0 for x in column(rows, "t_s")]
    dark = [float(r["sun_fraction"]) == 0.0 for r in rows]
    fig, (light_ax, err_ax) = plt.subplots(2, 1, figsize=(7, 6.4), sharex=True)
    light_ax.plot(t, column(rows, "worst"), color="k", lw=1.4, label="worst attitude, any face")
    light_ax.plot(t, column(rows, "hold_max"), color="C3", lw=2.4, alpha=0.5, label="hold, any face and roll")
    for n in range(1, 5):
        light_ax.plot(t, column(rows, f"hold_{n}"), lw=0.8, ls="--", label=f"hold, face {n} (roll 0)")
    threshold = float(rows[0]["dark_threshold"])
    light_ax.axhline(threshold, color="C2", lw=0.8, ls=":", label=f"dark threshold {threshold:g} I_max")
    light_ax.set(ylabel="reflected current [I_max]", ylim=(0, None),
                 title="The central body's reflected light over one orbit (the Sun at 1 AU)")
    light_ax.title.set_fontsize(10)
    light_ax.legend(fontsize=7, ncol=1, loc="center")  # the eclipse's middle holds no light
    estimators = [k[len("err_"):-len("_deg")] for k in rows[0] if k.startswith("err_") and not k.endswith("_thr_deg")]
    for i, e in enumerate(estimators):
        err_ax.plot(t, column(rows, f"err_{e}_deg"), color=f"C{i}", lw=1.2, label=f"{e}")
        err_ax.plot(t, column(rows, f"err_{e}_thr_deg"), color=f"C{i}", lw=0.8, ls="--",
                    label=f"{e}, dark threshold")
    err_ax.set(xlabel="time from the orbit's start [min]", ylabel="Sun-direction error in hold [deg]",
               ylim=(0, None))
    err_ax.legend(fontsize=7, ncol=1, loc="center")
    for ax in (light_ax, err_ax):
        ax.fill_between(t, 0, 1, where=dark, transform=ax.get_xaxis_transform(), color="0.85",
                        step="mid", label=None)
        ax.grid(alpha=0.3)
    save(fig, out, "albedo_orbit")


# ---- The HTML: numbers for people, tables that fit the page ----------------------------------
# Every number shown comes from summary.json. It is shown rounded (percent with the digits that
# matter, seconds to 0.1 s, fuel in grams to 4 significant digits) inside a <data> element whose
# value (and tooltip) is the exact number as summary.json has it, for machines and for checking.

STYLE = """
body{font-family:system-ui,sans-serif;max-width:1100px;margin:0 auto;padding:0 16px;line-height:1.4;color:#222}
h1{margin-bottom:0.2em}h2{margin-top:1.6em;border-bottom:1px solid #ccc}
table{width:100%;table-layout:fixed;border-collapse:collapse;margin:0.6em 0}
th,td{padding:3px 8px;border-bottom:1px solid #ddd;vertical-align:top;overflow-wrap:anywhere;word-break:break-word}
th{text-align:left;background:#f4f4f4}
td.n,th.n{text-align:right;font-variant-numeric:tabular-nums}
data{white-space:nowrap}
code{background:#f4f4f4;overflow-wrap:anywhere;white-space:pre-wrap}
img{max-width:100%;height:auto}
.headline{display:grid;grid-template-columns:repeat(auto-fit,minmax(200px,1fr));gap:10px;margin:1em 0}
.headline div{background:#f4f7fb;border:1px solid #d6e0ee;border-radius:6px;padding:8px 12px}
.headline b{display:block;font-size:1.5em;font-variant-numeric:tabular-nums}
.headline span{color:#555;font-size:0.9em}
.note{color:#555;font-size:0.9em}
"""


def envelope_values(rows, key):
    """A swept key's values in grid order (first seen first), as floats when all are numbers."""
    values = list(dict.fromkeys(r[key] for r in rows))
    try:
        return values, [float(v) for v in values]
    except ValueError:
        return values, None


def envelope(out, name):
    """The failure envelope of one sweep: success rate with its Wilson 95% band against the key
    (one key), or a map of the success rate over two keys; nothing drawn for more keys."""
    rows = read_csv(os.path.join(out, name + ".csv"))
    sweep = json.load(open(os.path.join(out, name + ".json")))
    keys = [k["key"] for k in sweep["keys"]]
    cases = sweep["cases"]
    if len(keys) == 1:
        labels, x = envelope_values(rows, keys[0])
        at = x if x is not None else list(range(len(labels)))
        rate, low, high = (column(rows, c) for c in ("success_rate", "wilson_low", "wilson_high"))
        fig, ax = plt.subplots(figsize=(7, 4))
        ax.fill_between(at, [100 * v for v in low], [100 * v for v in high], color="C0", alpha=0.25,
                        label="Wilson 95% interval")
        ax.plot(at, [100 * v for v in rate], "o-", color="C0", label="success rate")
        ax.axhline(99, color="C3", lw=1, ls="--", label="99%")
        if x is None:
            ax.set_xticks(at, labels)
        ax.set(xlabel=keys[0], ylabel="success rate [%]", ylim=(min(90.0, 100 * min(low) - 2), 100.5),
               title=f"Success against {keys[0]}, {cases:,} cases per point")
        ax.grid(alpha=0.3)
        ax.legend(loc="lower left")
    elif len(keys) == 2:
        ys, _ = envelope_values(rows, keys[0])
        xs, _ = envelope_values(rows, keys[1])
        grid = [[float("nan")] * len(xs) for _ in ys]
        for r in rows:
            grid[ys.index(r[keys[0]])][xs.index(r[keys[1]])] = 100 * float(r["success_rate"])
        fig, ax = plt.subplots(figsize=(1.2 + 0.8 * len(xs) + 1.5, 1.2 + 0.5 * len(ys) + 1.0))
        image = ax.imshow(grid, origin="lower", aspect="auto", cmap="RdYlGn", vmin=min(90.0, min(map(min, grid))),
                          vmax=100)
        for i, line in enumerate(grid):
            for j, v in enumerate(line):
                ax.text(j, i, f"{v:.1f}", ha="center", va="center", fontsize=8)
        ax.set_xticks(range(len(xs)), xs, rotation=45)
        ax.set_yticks(range(len(ys)), ys)
        ax.set(xlabel=keys[1], ylabel=keys[0], title=f"Success rate [%], {cases:,} cases per point")
        fig.colorbar(image, ax=ax, label="success rate [%]")
    else:
        return False
    save(fig, out, name)
    return True


def envelope_note(out, name):
    """Under an envelope: each point's successes and Wilson interval, exactly as envelope_N.csv holds them."""
    rows = read_csv(os.path.join(out, name + ".csv"))
    keys = list(rows[0].keys())[:list(rows[0].keys()).index("cases")] if rows else []
    head = "".join(f"<th>{html.escape(k)}</th>" for k in keys)
    parts = [f"<table><tr>{head}<th>successes</th><th>success rate (Wilson 95%)</th></tr>"]
    for r in rows:
        cells = "".join(f"<td><code>{html.escape(r[k])}</code></td>" for k in keys)
        g = {"successes": int(r["successes"]), "trials": int(r["cases"]), "success_rate": float(r["success_rate"]),
             "wilson95": [float(r["wilson_low"]), float(r["wilson_high"])]}
        parts.append(f"<tr>{cells}<td class='n'>{count(g['successes'])} / {count(g['trials'])}</td>"
                     f"<td class='n'>{rate_with_interval(g)}</td></tr>")
    return "".join(parts) + "</table>"


def envelopes(out, manifest):
    """The failure envelope section: one figure (or, for more than two keys, the table alone) per sweep."""
    parts = []
    for e in manifest.get("envelopes", []):
        name = e["name"]
        parts.append(f"<h2>Failure envelope — {html.escape(e['sweep'])}</h2>")
        png = os.path.join(out, name + ".png")
        if os.path.exists(png):
            with open(png, "rb") as f:
                data = base64.b64encode(f.read()).decode()
            parts.append(f"<img alt='{name}' src='data:image/png;base64,{data}'>")
        parts.append(envelope_note(out, name))
        parts.append(f"<p>Data: <code>{html.escape(manifest['figures'][name])}</code> ({name}.csv, {name}.json)</p>")
    return "".join(parts)


def exact(value):
    """A number exactly as summary.json has it (Python's repr is the shortest round-trip form too)."""
    return repr(value) if isinstance(value, float) else str(value)


def shown(value, text):
    """`text` for people, with the exact value kept beside it."""
    e = html.escape(exact(value))
    return f"<data value='{e}' title='{e}'>{html.escape(text)}</data>"


def percent(p):
    """A proportion in percent, with as many decimals as tell it from 0 and from 100%."""
    pct = 100.0 * p
    if min(p, 1.0 - p) < 1e-12:  # the end itself, to the last bits of a double
        return "0%" if p < 0.5 else "100%"
    gap = min(pct, 100.0 - pct)  # two significant digits of the nearer distance
    decimals = min(4, max(1, 1 - math.floor(math.log10(gap))))
    text = f"{pct:.{decimals}f}".rstrip("0")
    text += "0" if text.endswith(".") else ""
    if float(text) in (0.0, 100.0):  # closer to the end than four decimals show
        return "< 0.0001%" if pct < 50.0 else "> 99.9999%"
    return f"{text}%"


def significant(x, digits):
    """`x` to `digits` significant digits, in fixed notation with thousands separators."""
    if x == 0 or not math.isfinite(x):
        return f"{x:g}"
    decimals = max(0, digits - 1 - math.floor(math.log10(abs(x))))
    return f"{x:,.{decimals}f}"


def seconds(t):
    return "—" if t is None else shown(t, f"{t:,.1f} s")


def grams(kg):
    return shown(kg, f"{significant(1000.0 * kg, 4)} g")


def count(n):
    return shown(n, f"{n:,}")


def rate_with_interval(g):
    if g["trials"] == 0:
        return "—"
    low, high = g["wilson95"]
    return (f"{shown(g['success_rate'], percent(g['success_rate']))}<br>"
            f"<span class='note'>{shown(low, percent(low))} – {shown(high, percent(high))}</span>")


def described(distribution, key, cell):
    """One statistic of a distribution; "—" when it has no values."""
    return cell(distribution[key]) if distribution["count"] > 0 else "—"


def headline(summary):
    g = summary["all"]
    t, f = g["acquisition_time_s"], g["fuel_kg"]
    tiles = [
        ("cases", count(g["trials"]), f"successes: {count(g['successes'])}"),
        ("success rate", shown(g["success_rate"], percent(g["success_rate"])),
         "Wilson 95%: " + "–".join(shown(x, percent(x)) for x in g["wilson95"])),
        ("acquisition time, median", described(t, "median", seconds),
         f"p99 {described(t, 'p99', seconds)} (over the successes)"),
        ("fuel, median", described(f, "median", grams), f"p99 {described(f, 'p99', grams)} (over all cases)"),
    ]
    parts = ["<div class='headline'>"]
    for title, value, small in tiles:
        parts.append(f"<div><span>{title}</span><b>{value}</b><span>{small}</span></div>")
    parts.append("</div>")
    failures = summary.get("internal_failures", {}).get("count", 0)
    inconsistent = summary.get("inconsistent_readings")
    notes = [f"{count(failures)} cases failed internally (see the worst cases)."] if failures else []
    if inconsistent is not None:
        notes.append(f"Control cycles with an inconsistent reading: {count(inconsistent['total'])} "
                     f"(in {count(inconsistent['cases'])} cases).")
    if notes:
        parts.append(f"<p class='note'>{' '.join(notes)}</p>")
    return "".join(parts)


def summary_table(summary):
    groups = [("all", "all cases"), ("sun_in_view_at_start", "Sun in view at start"),
              ("sun_not_in_view_at_start", "Sun not in view at start")]
    rows = [("cases", lambda g: count(g["trials"])), ("successes", lambda g: count(g["successes"])),
            ("success rate (Wilson 95%)", rate_with_interval)]
    statistics = [("median", "median"), ("p95", "95th percentile"), ("p99", "99th percentile"),
                  ("max", "maximum"), ("mean", "mean")]
    for what, field, cell in [("acquisition time", "acquisition_time_s", seconds), ("fuel", "fuel_kg", grams)]:
        rows += [(f"{what}, {label}", lambda g, k=key, f=field, c=cell: described(g[f], k, c))
                 for key, label in statistics]
    parts = ["<table><colgroup><col style='width:28%'><col style='width:24%'><col style='width:24%'>"
             "<col style='width:24%'></colgroup><tr><th></th>"]
    parts += [f"<th class='n'>{label}</th>" for _, label in groups]
    parts.append("</tr>")
    for label, cell in rows:
        parts.append(f"<tr><td>{label}</td>" + "".join(f"<td class='n'>{cell(summary[k])}</td>" for k, _ in groups)
                     + "</tr>")
    parts.append("</table><p class='note'>Acquisition time over the successes, fuel over all cases; "
                 "percentiles interpolate linearly between cases.</p>")
    return "".join(parts)


def worst_table(summary):
    parts = ["<table><colgroup><col style='width:7%'><col style='width:10%'><col style='width:12%'>"
             "<col style='width:10%'><col style='width:13%'><col style='width:48%'></colgroup>"
             "<tr><th class='n'>case</th><th>result</th><th class='n'>acquisition</th><th class='n'>fuel</th>"
             "<th class='n'>final pointing error</th><th>why it failed; the command that reruns it alone</th></tr>"]
    for w in summary["worst"]:
        why = f"{html.escape(w['failure'])}<br>" if w.get("failure") else ""
        err = w.get("final_pointing_err_deg")
        err_cell = "—" if err is None else shown(err, f"{significant(err, 3)}°")
        result = "success" if w["success"] else "failure"
        parts.append(f"<tr><td class='n'>{shown(w['case'], str(w['case']))}</td><td>{result}</td>"
                     f"<td class='n'>{seconds(w['acquisition_time_s'])}</td><td class='n'>{grams(w['fuel_kg'])}</td>"
                     f"<td class='n'>{err_cell}</td><td>{why}<code>{html.escape(w['command'])}</code></td></tr>")
    parts.append("</table>")
    return "".join(parts)


def parameters_table(manifest):
    parts = ["<table><colgroup><col style='width:34%'><col style='width:36%'><col style='width:30%'></colgroup>"
             "<tr><th>key</th><th>value</th><th>from</th></tr>"]
    for key, value, origin in manifest["parameters"]:
        parts.append(f"<tr><td><code>{html.escape(key)}</code></td><td><code>{html.escape(value)}</code></td>"
                     f"<td><code>{html.escape(origin)}</code></td></tr>")
    parts.append("</table>")
    return "".join(parts)


def paper_figures_table(manifest):
    """The paper's figures beside this run's, as manifest.json's "paper_figures" lists them."""
    parts = ["<table><colgroup><col style='width:28%'><col style='width:11%'><col style='width:14%'>"
             "<col style='width:15%'><col style='width:32%'></colgroup>"
             "<tr><th>figure</th><th class='n'>the paper</th><th class='n'>ours</th><th>within?</th>"
             "<th>the command that reproduces ours</th></tr>"]
    for r in manifest["paper_figures"]:
        ours = html.escape(r["ours_shown"]) if r["ours"] is None else shown(r["ours"], r["ours_shown"])
        if r["where"]:
            ours += f"<br><span class='note'>{html.escape(r['where'])}</span>"
        mark = ("✓ yes: " if r["within"] else "✗ no: ") + html.escape(r["acceptance"])
        parts.append(f"<tr><td>{html.escape(r['figure'])}</td><td class='n'>{html.escape(r['paper_shown'])}</td>"
                     f"<td class='n'>{ours}</td><td>{mark}</td><td><code>{html.escape(r['command'])}</code></td></tr>")
    parts.append("</table><p class='note'>Ours come from this run: the error map and the test turn with the "
                 "paper's estimator, the campaign with the configured one. The paper does not publish its "
                 "α_M, ε_PR or the test turn's start; <code>heliotrope report --config scenarios/paper2019.toml"
                 "</code> runs the configuration fitted to its figures.</p>")
    return "".join(parts)


CAPTIONS = {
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
    "campaign_time_vs_phase": "Campaign — acquisition time against the orbit phase",
    "turn_eclipse": "A turn through an eclipse — modes, fuel and the visible Sun fraction",
    "albedo_orbit": "Albedo — the reflected light over one orbit and the error it makes in hold",
}


def eclipse_turn_note(manifest):
    """Which case the turn through an eclipse is, and why that one."""
    turn = manifest["eclipse_turn"]
    dark = html.escape(f"{turn['eclipse_s']:,.1f} s")  # from manifest.json, not summary.json
    return (f"<p class='note'>Case {html.escape(str(turn['case']))} of the campaign, rerun alone: "
            f"{html.escape(turn['chosen'])}; its time with the Sun's disc partly or wholly hidden: {dark}.</p>")


def phase_note(manifest):
    return ("<p class='note'>Above, the phase each case draws, at the epoch of its elements; its run starts "
            "<code>epoch_offset_s</code> later, many orbits on, so that phase does not tell where it starts. "
            "Below, where it starts: the angle from orbit midnight, computed by the report from each case's "
            "orbit and the ephemeris at its start (<code>campaign_phase.csv</code>).</p>")


def albedo_orbit_note(manifest):
    return ("<p class='note'>Above, the Moon's (or the Earth's) light on each face: in hold (the Sun on the "
            "boresight) at roll 0, the largest at any roll, and the largest any attitude gives; grey, the "
            "Sun fully hidden. Below, the angle from each single-reading estimator's Sun to the true one in "
            "hold, from the eclipse-dimmed direct currents plus the reflected ones, without and with the "
            "flight software's dark threshold (gaps: no Sun found). docs/albedo.md explains both.</p>")


NOTES = {"campaign_time_vs_phase": phase_note, "turn_eclipse": eclipse_turn_note,
         "albedo_orbit": albedo_orbit_note}


def figures(out, manifest):
    parts = []
    for name, caption in CAPTIONS.items():
        if name not in manifest["figures"]:
            continue  # the orbit's figures, only with an orbit
        with open(os.path.join(out, name + ".png"), "rb") as f:
            data = base64.b64encode(f.read()).decode()
        parts.append(f"<h2>{html.escape(caption)}</h2><img alt='{name}' src='data:image/png;base64,{data}'>"
                     f"{NOTES[name](manifest) if name in NOTES else ''}<p>Data: <code>{html.escape(manifest['figures'][name])}</code> "
                     f"(figure: {name}.png, {name}.svg)</p>")
    return "".join(parts)


def replays(manifest):
    """The runs' 3-D replays (manifest.json's "replays"): a link to each page, its size and command."""
    pages = manifest.get("replays", [])
    if not pages:
        return ""
    parts = ["<h2>Replays — watch the turns in 3-D</h2>"
             "<p class='note'>Each page opens offline from this folder (three.js and the run are inlined): "
             "the body with its sensor and thrusters, the Sun and the target, a time slider and plots in "
             "step. docs/report.md explains the view.</p><table><colgroup><col style='width:30%'>"
             "<col style='width:10%'><col style='width:60%'></colgroup>"
             "<tr><th>run</th><th class='n'>size</th><th>the commands that make it</th></tr>"]
    for r in pages:
        page = html.escape(r["page"])
        size = html.escape(f"{r['bytes'] / 1e6:.2f} MB")
        parts.append(f"<tr><td><a href='{page}'>{html.escape(r['what'])}</a></td><td class='n'>{size}</td>"
                     f"<td><code>{html.escape(r['command'])}</code></td></tr>")
    parts.append("</table>")
    return "".join(parts)


def report(out, summary):
    manifest = json.load(open(os.path.join(out, "manifest.json")))
    parts = ["<!DOCTYPE html><html><head><meta charset='utf-8'>"
             "<meta name='viewport' content='width=device-width, initial-scale=1'>"
             f"<title>heliotrope report</title><style>{STYLE}</style></head><body>",
             "<h1>heliotrope report</h1>",
             f"<p>Made by <code>{html.escape(manifest['command'])}</code>.</p>",
             headline(summary),
             "<p class='note'>Numbers are rounded for reading; hover one for its exact value in "
             "<code>campaign/summary.json</code>.</p>",
             "<h2>Campaign summary</h2>", summary_table(summary),
             "<h3>Worst cases</h3><p class='note'>Failures first, by final pointing error; then the slowest "
             "acquisitions.</p>", worst_table(summary),
             "<h2>The paper's figures beside this run's</h2>", paper_figures_table(manifest),
             replays(manifest),
             figures(out, manifest),
             envelopes(out, manifest),
             "<h2>Parameters</h2>", parameters_table(manifest),
             "</body></html>\n"]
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
    manifest = json.load(open(os.path.join(out, "manifest.json")))
    if "campaign_time_vs_phase" in manifest["figures"]:
        campaign_time_vs_phase(out)
    if "turn_eclipse" in manifest["figures"]:
        turn_eclipse(out, manifest)
    if "albedo_orbit" in manifest["figures"]:
        albedo_orbit(out, manifest)
    for e in manifest.get("envelopes", []):
        envelope(out, e["name"])
    report(out, summary)


if __name__ == "__main__":
    main()
