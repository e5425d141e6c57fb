#!/usr/bin/python3
"""Charts of a sweep: each outcome against the first varied parameter, one line per value of
the others (matplotlib, Agg). Reads DIR/sweep.json, writes DIR/charts/<outcome>.png.

Usage: sweep_charts.py DIR
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

UNITS = {"bound_fraction": "", "bound_mass": "kg", "orbiting_mass": "kg", "roche_limit": "m",
         "escaping_mass": "kg", "sink_mass": "kg", "sinks": "", "central_density": "kg/m³"}


def number(value):
    """A varied value as a number for the x axis: a TOML number, or an array's first element
    (a position); None for anything else (then the members are placed by index)."""
    text = value.strip().strip("[]").split(",")[0]
    try:
        return float(text)
    except ValueError:
        return None


def main(folder):
    manifest = json.load(open(os.path.join(folder, "sweep.json")))
    members = [m for m in manifest["members"] if m.get("state") == "done"]
    keys = [p["key"] for p in manifest["vary"]]
    names = []
    for m in members:
        for name in m.get("outcomes", {}):
            if name not in names:
                names.append(name)
    os.makedirs(os.path.join(folder, "charts"), exist_ok=True)
    x_key = keys[0]
    x_values = [p["values"] for p in manifest["vary"]][0]
    numeric = all(number(v) is not None for v in x_values)
    x_label = x_key + ("[0]" if x_values[0].strip().startswith("[") else "")
    for name in names:
        fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=100)
        groups = {}
        for m in members:
            if name not in m["outcomes"]:
                continue
            rest = " ".join(f"{k}={m['values'][k]}" for k in keys[1:])
            value = m["values"][x_key]
            x = number(value) if numeric else x_values.index(value)
            groups.setdefault(rest, []).append((x, m["outcomes"][name]))
        for rest, points in groups.items():
            points.sort()
            ax.plot([p[0] for p in points], [p[1] for p in points], "o-", label=rest or None)
        if not numeric:
            ax.set_xticks(range(len(x_values)), x_values)
        ax.set_xlabel(x_label)
        unit = UNITS.get(name, "")
        ax.set_ylabel(name + (f" ({unit})" if unit else ""))
        if len(groups) > 1:
            ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        ax.set_title(f"{name} against {x_key}", fontsize=10)
        fig.tight_layout()
        fig.savefig(os.path.join(folder, "charts", name + ".png"))
        plt.close(fig)


if __name__ == "__main__":
    main(sys.argv[1])
