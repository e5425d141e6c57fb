#!/usr/bin/python3
"""What gravity's speed costs in accuracy, measured and charted.

Runs `sphlab bench gravity --json` for Barnes-Hut (theta 0.3, 0.5, 0.7, 1.0; monopole and
quadrupole) and the cell-cell method (several accuracy parameters) on Plummer spheres of 1e4, 1e5
and 1e6 particles, and `sphlab bench momentum --json` (the thesis's Figure 39 experiment), then
writes to OUT:
  accuracy.csv, accuracy.png   rms relative force error against seconds per evaluation
  momentum.csv, momentum.png   total momentum per unit mass over 200 steps, per method
Usage (from the repository root, after ./setup.sh run or test):
  sim/gravity/make_charts.py [--sphlab build/sphlab] [--out output/gravity] [--quick]
--quick stops at 1e5 particles. The full run takes about three minutes on two cores.
"""
import argparse
import csv
import json
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

BARNES_HUT_THETAS = [0.3, 0.5, 0.7, 1.0]
FMM_THETAS = [0.25, 0.34, 0.5, 0.7]


def bench(sphlab, args):
    result = subprocess.run([sphlab, "bench", *args, "--json"], check=True, capture_output=True, text=True)
    return [json.loads(line) for line in result.stdout.splitlines() if line.startswith("{")]


def accuracy_runs(sphlab, sizes):
    rows = []
    for n in sizes:
        repeats = "3" if n <= 100000 else "2"
        configs = []
        if n <= 100000:
            configs.append(["--method", "direct", "--repeats", "1"])
        for theta in BARNES_HUT_THETAS:
            for monopole in (True, False):
                configs.append(["--method", "barnes-hut", "--theta", str(theta), "--repeats", repeats]
                               + (["--monopole"] if monopole else []))
        for theta in FMM_THETAS:
            configs.append(["--method", "fmm", "--theta", str(theta), "--repeats", repeats])
        for config in configs:
            row = bench(sphlab, ["gravity", "--n", str(n), *config])[-1]
            label = row["method"] + ("" if row["method"] != "barnes-hut" else
                                     (" quadrupole" if row["quadrupole"] else " monopole"))
            row["label"] = label
            rows.append(row)
            print(f"n={n:>8} {label:<22} theta={row['theta']}: {row['seconds']:.4g} s, "
                  f"rms {row['rms_rel_error']:.3g}, momentum {row['momentum_violation']:.2g}", flush=True)
    return rows


def write_csv(path, rows, keys):
    with open(path + ".partial", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        writer.writeheader()
        writer.writerows(rows)
    os.replace(path + ".partial", path)


def accuracy_chart(path, rows):
    sizes = sorted({r["n"] for r in rows})
    fig, axes = plt.subplots(1, len(sizes), figsize=(5 * len(sizes), 4.5), squeeze=False)
    styles = {"barnes-hut monopole": ("tab:orange", "o--"), "barnes-hut quadrupole": ("tab:red", "s-"),
              "fmm": ("tab:blue", "D-")}
    for ax, n in zip(axes[0], sizes):
        for label, (colour, marker) in styles.items():
            pts = sorted((r["seconds"], r["rms_rel_error"], r["theta"]) for r in rows
                         if r["n"] == n and r["label"] == label)
            if not pts:
                continue
            ax.plot([p[0] for p in pts], [p[1] for p in pts], marker, color=colour, label=label)
            for s, e, t in pts:
                ax.annotate(f"{t:g}", (s, e), textcoords="offset points", xytext=(4, 4), fontsize=7)
        direct = [r for r in rows if r["n"] == n and r["method"] == "direct"]
        if direct:
            ax.axvline(direct[0]["seconds"], color="grey", ls=":", label="direct summation")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("seconds per force evaluation (2 threads, tree build included)")
        ax.set_ylabel("rms relative force error")
        ax.set_title(f"Plummer sphere, N = {n:.0e}")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Gravity: speed against accuracy (labels: theta)")
    fig.tight_layout()
    fig.savefig(path + ".partial.png", dpi=110)
    os.replace(path + ".partial.png", path)


def momentum_chart(path, rows):
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for method, colour in (("direct", "black"), ("barnes-hut", "tab:red"), ("fmm", "tab:blue")):
        pts = [r for r in rows if r["method"] == method]
        ax.plot([r["step"] for r in pts], [max(r["momentum_per_mass"], 1e-20) for r in pts],
                color=colour, label={"barnes-hut": "Barnes-Hut, theta = 0.5"}.get(method, method))
    ax.set_yscale("log")
    ax.set_xlabel("step")
    ax.set_ylabel("|total momentum| / total mass")
    ax.set_title("Thesis Figure 39 redone: 1,000 particles from rest, 200 steps")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path + ".partial.png", dpi=110)
    os.replace(path + ".partial.png", path)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sphlab", default="build/sphlab")
    parser.add_argument("--out", default="output/gravity")
    parser.add_argument("--quick", action="store_true", help="stop at 1e5 particles")
    args = parser.parse_args()
    if not os.access(args.sphlab, os.X_OK):
        sys.exit(f"{args.sphlab}: not built (run ./setup.sh run first)")
    os.makedirs(args.out, exist_ok=True)

    momentum = bench(args.sphlab, ["momentum", "--n", "1000", "--steps", "200"])
    write_csv(os.path.join(args.out, "momentum.csv"), momentum,
              ["method", "n", "step", "time", "momentum_per_mass", "p_x", "p_y", "p_z"])
    momentum_chart(os.path.join(args.out, "momentum.png"), momentum)

    sizes = [10000, 100000] if args.quick else [10000, 100000, 1000000]
    rows = accuracy_runs(args.sphlab, sizes)
    write_csv(os.path.join(args.out, "accuracy.csv"), rows,
              ["n", "label", "method", "theta", "quadrupole", "seconds", "build_seconds",
               "interactions_per_particle", "cell_terms_per_particle", "pair_terms_per_particle",
               "rms_rel_error", "max_rel_error", "momentum_violation", "threads"])
    accuracy_chart(os.path.join(args.out, "accuracy.png"), rows)
    print(f"wrote {args.out}/accuracy.csv, accuracy.png, momentum.csv, momentum.png")


if __name__ == "__main__":
    main()
