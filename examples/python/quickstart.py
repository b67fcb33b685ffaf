"""heliotrope from Python in three steps (docs/python.md):

1. the four currents over a grid of Sun directions, and the paper's recovery of the Sun from
   them, its error mapped over the field of view (currents.png);
2. one turn to the Sun and hold, its trace plotted (turn.png);
3. a Monte Carlo campaign, summarised from its cases.

    PYTHONPATH=build/release/python python3 examples/python/quickstart.py --out quickstart
"""

import argparse
import os

import matplotlib

if "MPLBACKEND" not in os.environ:
    matplotlib.use("Agg")  # files only: no window
import matplotlib.pyplot as plt
import numpy as np

import heliotrope


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", default="quickstart", help="folder for the figures")
    parser.add_argument("--cases", type=int, default=1000, help="campaign cases")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)

    # 1. Currents and recovery over the field of view: alpha off the boresight, phi around it.
    alpha_deg, phi_deg = np.meshgrid(np.linspace(0.0, 89.0, 179), np.linspace(-180.0, 180.0, 361))
    a, p = np.radians(alpha_deg), np.radians(phi_deg)
    sun_s = np.stack([np.cos(a), np.sin(a) * np.cos(p), np.sin(a) * np.sin(p)], axis=-1).reshape(-1, 3)
    currents = heliotrope.currents(sun_s)  # (N, 4), in I_max
    paper = heliotrope.recover(currents, "paper")
    # The angle between the estimate and the truth (atan2: exact near zero, unlike arccos).
    cross = np.linalg.norm(np.cross(paper["sun_s"], sun_s), axis=1)
    error_deg = np.degrees(np.arctan2(cross, np.sum(paper["sun_s"] * sun_s, axis=1)))
    error_deg = error_deg.reshape(alpha_deg.shape)
    exact = error_deg.max(axis=0) < 1e-6
    print(f"{len(sun_s)} directions: the paper's recovery is exact (< 1e-6 deg) up to alpha = "
          f"{alpha_deg[0][np.argmin(exact) - 1]:.1f} deg; "
          f"its largest error is {error_deg.max():.1f} deg (at alpha = "
          f"{alpha_deg.flat[np.argmax(error_deg)]:.1f} deg)")

    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    row = np.argmin(np.abs(phi_deg[:, 0] - 30.0))
    for k in range(4):
        left.plot(alpha_deg[row], currents.reshape(*alpha_deg.shape, 4)[row, :, k], label=f"i{k + 1}")
    left.set(xlabel="alpha [deg] (phi = 30 deg)", ylabel="current [I_max]", title="the four cells")
    left.legend()
    mesh = right.pcolormesh(alpha_deg, phi_deg, error_deg, shading="auto", cmap="viridis")
    right.set(xlabel="alpha [deg]", ylabel="phi [deg]", title="paper's recovery: error [deg]")
    fig.colorbar(mesh, ax=right)
    fig.savefig(os.path.join(args.out, "currents.png"), dpi=110)

    # 2. One turn (the paper's test turn: the Sun first seen at alpha = 85 deg) and its trace.
    run = heliotrope.simulate(trace=True)
    trace = run["trace"]
    print(f"test turn: success {run['success']}, acquired at {run['acquisition_time_s']} s, "
          f"fuel {run['fuel_kg']:.4f} kg in {run['pulses']} pulses")
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True, constrained_layout=True)
    top.plot(trace["t_s"], trace["alpha_true_deg"], label="true")
    top.plot(trace["t_s"], trace["alpha_est_deg"], "--", label="estimated")
    top.set(ylabel="alpha [deg]", title="turn to the Sun and hold")
    top.legend()
    for axis in "xyz":
        bottom.plot(trace["t_s"], trace[f"w_{axis}_deg_s"], label=f"w_{axis}")
    bottom.set(xlabel="t [s]", ylabel="rate [deg/s]")
    bottom.legend()
    fig.savefig(os.path.join(args.out, "turn.png"), dpi=110)

    # 3. A campaign: its cases as arrays, its summary as summary.json has it.
    result = heliotrope.campaign(args.cases, seed=1)
    cases, summary = result["cases"], result["summary"]
    ok = cases["success"]
    print(f"campaign: {ok.sum()}/{len(ok)} success "
          f"(Wilson 95% {100 * summary['all']['wilson95'][0]:.2f}%..{100 * summary['all']['wilson95'][1]:.2f}%); "
          f"acquisition median {np.median(cases['acquisition_time_s'][ok]):.0f} s, "
          f"p95 {np.percentile(cases['acquisition_time_s'][ok], 95):.0f} s; "
          f"fuel p95 {np.percentile(cases['fuel_kg'], 95):.4f} kg")
    print(f"wrote {args.out}/currents.png and {args.out}/turn.png")


if __name__ == "__main__":
    main()
