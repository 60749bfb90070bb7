#!/usr/bin/python3
"""Plot a pull-out study (geospar study; its folder holds study.csv and each case's output):
FOLDER/study-<key>.png for each varied key with numbers: T_max against the key, the mean
over the seeds with their spread (min to max) as error bars, each seed's case as a dot,
the estimates (frictional limit equilibrium, and with the bend gain) as lines, and a
cross on the axis at a value where a case failed;
FOLDER/study-curves.png: every done case's tension against head displacement, overlaid.
Prints one line per plot written.
Usage: plot_study.py FOLDER"""
import csv
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

SHEET = "sheet"
FIXED = ("case", "seed", "status", "T_max_kN_per_m", "head_displacement_at_T_max_m", "analytic_kN_per_m",
         "analytic_runout_kN_per_m", "analytic_legs_kN_per_m", "analytic_with_bend_gain_kN_per_m",
         "soil_displacement_ratio", "steps", "wall_s", "output", "message")


def number(text):
    try:
        return float(text)
    except ValueError:
        return float("nan")


def plot_key(rows, key, out):
    done = [r for r in rows if r["status"] == "done"]
    values = sorted({number(r[key]) for r in done if np.isfinite(number(r[key]))})
    if not values:
        return False
    fig, ax = plt.subplots(figsize=(7, 5), constrained_layout=True)
    means, lows, highs, frictional, bent = [], [], [], [], []
    for v in values:
        at = [r for r in done if number(r[key]) == v]
        t = np.array([number(r["T_max_kN_per_m"]) for r in at])
        ax.plot([v] * len(t), t, ".", color="tab:blue", alpha=0.5)
        means.append(t.mean())
        lows.append(t.mean() - t.min())
        highs.append(t.max() - t.mean())
        frictional.append(np.mean([number(r["analytic_kN_per_m"]) for r in at]))
        bent.append(np.mean([number(r["analytic_with_bend_gain_kN_per_m"]) for r in at]))
    ax.errorbar(values, means, yerr=[lows, highs], fmt="o-", color="tab:blue", capsize=4,
                label="DEM T_max (mean over the seeds; bars: their spread)")
    ax.plot(values, frictional, "--", color="black", linewidth=1, label="frictional limit equilibrium")
    if not np.allclose(bent, frictional):
        ax.plot(values, bent, ":", color="black", linewidth=1, label="with the bend gain at the trench lip")
    failed = sorted({number(r[key]) for r in rows if r["status"] == "failed" and np.isfinite(number(r[key]))})
    if failed:
        ax.plot(failed, [0.0] * len(failed), "x", color="tab:red", markersize=9, clip_on=False,
                label="a case failed (its message: study.csv)")
    ax.set_xlabel(key)
    ax.set_ylabel("T_max (kN/m)")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=8)
    fig.savefig(out, dpi=150)
    plt.close(fig)
    return True


def plot_curves(folder, rows, keys, out):
    fig, ax = plt.subplots(figsize=(7, 5), constrained_layout=True)
    drawn = 0
    for r in rows:
        path = os.path.join(folder, r["output"])
        if r["status"] != "done" or not os.path.exists(path):
            continue
        with h5py.File(path, "r") as f:
            series = f["timeseries"]
            tension = series[f"{SHEET}.pull_tension"][...] / 1e3
            head = np.column_stack([series[f"{SHEET}.head_x"][...], series[f"{SHEET}.head_y"][...]])
        u = np.linalg.norm(head - head[0], axis=1) * 1e3
        label = ", ".join(f"{k} = {r[k]}" for k in keys) + (f", seed {r['seed']}" if r["seed"] else "")
        ax.plot(u, tension, linewidth=1, label=label)
        drawn += 1
    ax.set_xlabel("head displacement u (mm)")
    ax.set_ylabel("pull-out tension T (kN/m)")
    ax.set_ylim(bottom=0)
    if drawn <= 12:
        ax.legend(fontsize=7)
    fig.savefig(out, dpi=150)
    plt.close(fig)
    return drawn > 0


def main(folder):
    with open(os.path.join(folder, "study.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    keys = [k for k in rows[0].keys() if k not in FIXED] if rows else []
    for key in keys:
        out = os.path.join(folder, f"study-{key}.png")
        if plot_key(rows, key, out):
            print(f"T_max against {key}: {out}")
    out = os.path.join(folder, "study-curves.png")
    if plot_curves(folder, rows, keys, out):
        print(f"tension against head displacement, every case: {out}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
