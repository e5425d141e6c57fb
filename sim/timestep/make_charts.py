#!/usr/bin/python3
"""Charts of what block time steps save and cost, from `sphlab bench timesteps`.

Reads FOLDER/timesteps.csv (one row per configuration) and FOLDER/time_bins.csv (particles per
octave of their own safe step, and per limit that set it, at every synchronisation of the block
run at the scene's Courant number) and writes to FOLDER:
  timesteps.png   particle-force evaluations and wall time per configuration, and the relative
                  energy error against the force evaluations
  time_bins.png   particles per safe step size at the start, the middle and the end of the run
                  (thesis Figure 14), which limit sets them, and the most individual steps could
                  save with that spread of steps over the run, against what the block runs saved
`sphlab bench timesteps` runs this itself; by hand (from the repository root):
  sim/timestep/make_charts.py output/bench_timesteps/giant_impact
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def label(row):
    if row["integrator"] == "beeman":
        name = "Beeman"
    else:
        name = "block leapfrog" if row["block"] == "true" else "global leapfrog"
    text = f"{name}, C0={float(row['courant']):g}"
    if row["block"] == "true":
        text += ", max_dt " + (f"{float(row['max_dt']):.3g} s" if row["max_dt"] else "free")
    return text


def configurations_chart(rows, path):
    names = [label(r) for r in rows]
    colours = ["tab:orange" if r["block"] == "true" else "tab:blue" for r in rows]
    evaluations = [float(r["force_evaluations"]) for r in rows]
    wall = [float(r["wall_seconds"]) for r in rows]
    energy = [max(abs(float(r["energy_error"])), 1e-16) for r in rows]
    scene = rows[0]["scene"]
    fig, axes = plt.subplots(1, 3, figsize=(17, 5.5))
    y = range(len(rows))
    axes[0].barh(y, evaluations, color=colours)
    axes[0].set_yticks(list(y), names)
    axes[0].invert_yaxis()
    axes[0].set_xlabel("particle-force evaluations")
    axes[1].barh(y, wall, color=colours)
    axes[1].set_yticks(list(y), [""] * len(rows))
    axes[1].invert_yaxis()
    axes[1].set_xlabel(f"wall time (s, {rows[0]['threads']} threads)")
    for r, x, e, c in zip(rows, evaluations, energy, colours):
        marker = "s" if r["integrator"] == "beeman" else "o"
        axes[2].scatter(x, e, color=c, marker=marker)
        axes[2].annotate(label(r), (x, e), fontsize=7, xytext=(4, 2), textcoords="offset points")
    axes[2].set_xscale("log")
    axes[2].set_yscale("log")
    axes[2].set_xlabel("particle-force evaluations")
    axes[2].set_ylabel("|relative energy error| at the end")
    end = float(rows[0]["end_time"])
    fig.suptitle(f"{scene}: {rows[0]['particles']} particles to t = {end:.4g} s "
                 "(blue: global steps, orange: block steps)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


LIMITS = (("set_by_cfl", "CFL, eq. (56)", "tab:blue"),
          ("set_by_force", "force, eq. (58)", "tab:red"),
          ("set_by_velocity", "velocity, eq. (59)", "tab:green"))


def bins_chart(bins, rows, path):
    times = sorted({float(b["time"]) for b in bins})
    if not times:
        return
    picks = sorted({times[0], times[len(times) // 2], times[-1]})
    at = {t: [b for b in bins if float(b["time"]) == t] for t in times}
    fig, axes = plt.subplots(1, 3, figsize=(18, 5.2))
    ax = axes[0]
    for i, t in enumerate(picks):
        steps = [float(b["step_from"]) for b in at[t]]
        counts = [int(b["particles"]) for b in at[t]]
        # Octaves [2^k, 2^(k+1)): bars side by side within each octave, one colour per time.
        width = 0.25
        lefts = [s * 2 ** (width * i) for s in steps]
        ax.bar(lefts, counts, width=[s * (2 ** width - 1) for s in lefts], align="edge",
               label=f"t = {t:.4g} s")
    ax.set_xscale("log")
    ax.set_xlabel("safe time step of the particle (s), octaves")
    ax.set_ylabel("particles")
    ax.set_title("Particles per time-step size (thesis Figure 14)")
    ax.legend(fontsize=8)

    # What sets the steps, in the middle of the run (older CSVs lack the columns).
    ax = axes[1]
    middle = picks[len(picks) // 2]
    octaves = sorted(at[middle], key=lambda b: float(b["step_from"]))
    if octaves and "set_by_cfl" in octaves[0]:
        steps = [float(b["step_from"]) for b in octaves]
        bottom = [0] * len(octaves)
        for key, name, colour in LIMITS:
            counts = [int(b[key]) for b in octaves]
            ax.bar(steps, counts, width=[s * (2 ** 0.8 - 1) for s in steps], align="edge",
                   bottom=bottom, color=colour, label=name)
            bottom = [b + c for b, c in zip(bottom, counts)]
        ax.set_xscale("log")
        ax.legend(fontsize=8)
    ax.set_xlabel("safe time step of the particle (s), octaves")
    ax.set_ylabel("particles")
    ax.set_title(f"Which limit sets each step, t = {middle:.4g} s")

    ax = axes[2]
    if "ideal_saving" in bins[0]:
        ax.plot(times, [float(at[t][0]["ideal_saving"]) for t in times], color="black",
                label="if every particle took exactly its own step (the most possible)")
    # What the block runs reached over the whole run, against global leapfrog at their C0.
    for r in rows:
        if r["block"] == "true" and r["saving_vs_global"]:
            ax.axhline(float(r["saving_vs_global"]), color="tab:orange", lw=0.8, ls="--")
    ax.plot([], [], color="tab:orange", lw=0.8, ls="--", label="block leapfrog runs, measured")
    ax.set_ylim(bottom=1)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("x fewer force evaluations than the smallest global step")
    ax.set_title("What the spread of safe steps allows, at each synchronisation")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    folder = sys.argv[1]
    with open(os.path.join(folder, "timesteps.csv")) as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(folder, "time_bins.csv")) as f:
        bins = list(csv.DictReader(f))
    if not rows:
        sys.exit("no configurations in timesteps.csv")
    configurations_chart(rows, os.path.join(folder, "timesteps.png"))
    bins_chart(bins, rows, os.path.join(folder, "time_bins.png"))
    print(f"wrote {os.path.join(folder, 'timesteps.png')} and {os.path.join(folder, 'time_bins.png')}")


if __name__ == "__main__":
    main()
