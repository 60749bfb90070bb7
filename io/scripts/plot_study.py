#!/usr/bin/python3
"""Plot a pull-out study (geospar study; its folder holds study.csv and each case's output):
FOLDER/study-<key>.png for each varied key with numbers: T_peak (the largest moving mean
of T) against the key, the mean over the seeds with their spread (min to max) as error
bars, each seed's case as a dot (an open one where the cap ended its pull before the
peak was passed), each case's raw T_max as a faint cross, the estimates (frictional limit
equilibrium, and with the bend gain) as lines, and a cross on the axis at a value where
a case failed;
FOLDER/study-curves.png: every done case's tension against head displacement, overlaid,
its T_peak marked at the middle of its window.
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

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_pullout  # noqa: E402  (the head's displacement along the pull, read as its plots read it)

SHEET = "sheet"
FIXED = ("case", "seed", "status", "T_peak_kN_per_m", "head_displacement_at_T_peak_m", "T_max_kN_per_m",
         "head_displacement_at_T_max_m", "analytic_kN_per_m", "analytic_runout_kN_per_m", "analytic_legs_kN_per_m",
         "analytic_with_bend_gain_kN_per_m", "soil_displacement_ratio", "pull_end", "pulled_m", "steps",
         "wall_s", "output", "message")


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
        t = np.array([number(r["T_peak_kN_per_m"]) for r in at])
        capped = np.array([r["pull_end"] == "cap" for r in at])
        ax.plot([v] * int((~capped).sum()), t[~capped], ".", color="tab:blue", alpha=0.5)
        ax.plot([v] * int(capped.sum()), t[capped], "o", mfc="none", color="tab:blue", alpha=0.5)
        ax.plot([v] * len(at), [number(r["T_max_kN_per_m"]) for r in at], "x", color="tab:gray", alpha=0.4)
        means.append(t.mean())
        lows.append(t.mean() - t.min())
        highs.append(t.max() - t.mean())
        frictional.append(np.mean([number(r["analytic_kN_per_m"]) for r in at]))
        bent.append(np.mean([number(r["analytic_with_bend_gain_kN_per_m"]) for r in at]))
    ax.errorbar(values, means, yerr=[lows, highs], fmt="o-", color="tab:blue", capsize=4,
                label="DEM T_peak (mean over the seeds; bars: their spread; open: the cap ended the pull)")
    ax.plot([], [], "x", color="tab:gray", alpha=0.4, label="each case's raw T_max")
    ax.plot(values, frictional, "--", color="black", linewidth=1, label="frictional limit equilibrium")
    if not np.allclose(bent, frictional):
        ax.plot(values, bent, ":", color="black", linewidth=1, label="with the bend gain at the trench lip")
    failed = sorted({number(r[key]) for r in rows if r["status"] == "failed" and np.isfinite(number(r[key]))})
    if failed:
        ax.plot(failed, [0.0] * len(failed), "x", color="tab:red", markersize=9, clip_on=False,
                label="a case failed (its message: study.csv)")
    ax.set_xlabel(key)
    ax.set_ylabel("T_peak (kN/m)")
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
            tension = f["timeseries"][f"{SHEET}.pull_tension"][...] / 1e3
            u = plot_pullout.pulled(f) * 1e3
        label = ", ".join(f"{k} = {r[k]}" for k in keys) + (f", seed {r['seed']}" if r["seed"] else "")
        line, = ax.plot(u, tension, linewidth=1, label=label)
        ax.plot(number(r["head_displacement_at_T_peak_m"]) * 1e3, number(r["T_peak_kN_per_m"]), "o",
                color=line.get_color(), markersize=4)
        drawn += 1
    ax.set_xlabel("head displacement along the pull u (mm)")
    ax.set_ylabel("pull-out tension T (kN/m)")
    ax.set_ylim(bottom=0)
    ax.set_title("dots: each case's T_peak, at the middle of its window", fontsize=9)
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
            print(f"T_peak against {key}: {out}")
    out = os.path.join(folder, "study-curves.png")
    if plot_curves(folder, rows, keys, out):
        print(f"tension against head displacement, every case: {out}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
