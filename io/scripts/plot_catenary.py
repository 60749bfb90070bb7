#!/usr/bin/env python3
"""The last snapshot of a hanging sheet against the catenary through its two ends.

Usage: /usr/bin/python3 io/scripts/plot_catenary.py RUN.h5 OUT.png

The chain's length L is read from its first snapshot (the nodes at rest length).
With the ends at (x0, y0) and (x1, y1) at the same height, span 2a = x1 − x0, the
inextensible catenary is y = y0 + c·cosh((x − xm)/c) − c·cosh(a/c), with
L = 2c·sinh(a/c) solved for c by Newton; its sag is c·(cosh(a/c) − 1).
"""
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def nodes(group, index):
    snap = group[index]
    order = np.argsort(snap["gid"][:])
    return snap["position"][:][order]


def catenary_parameter(a, length):
    c = a
    for _ in range(200):
        f = 2.0 * c * np.sinh(a / c) - length
        df = 2.0 * np.sinh(a / c) - 2.0 * a / c * np.cosh(a / c)
        c -= f / df
    return c


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    with h5py.File(sys.argv[1], "r") as f:
        group = f["snapshots/sheet_nodes"]
        keys = sorted(group.keys())
        first, last = nodes(group, keys[0]), nodes(group, keys[-1])
        time = group[keys[-1]].attrs["time"]
    length = np.sum(np.linalg.norm(np.diff(first, axis=0), axis=1))
    (x0, y0), (x1, _) = last[0], last[-1]
    a, xm = 0.5 * (x1 - x0), 0.5 * (x0 + x1)
    c = catenary_parameter(a, length)
    x = np.linspace(x0, x1, 400)
    y = y0 + c * np.cosh((x - xm) / c) - c * np.cosh(a / c)
    sag_analytic = c * (np.cosh(a / c) - 1.0)
    sag_chain = y0 - last[:, 1].min()
    print(f"L = {length:.4f} m, span = {2 * a:.4f} m: catenary sag {sag_analytic:.5f} m, "
          f"chain sag {sag_chain:.5f} m ({100 * (sag_chain / sag_analytic - 1):+.3f} %)")
    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.plot(x, y, "k-", lw=1.5, label=f"catenary, sag {sag_analytic * 1000:.1f} mm")
    ax.plot(last[:, 0], last[:, 1], "o", ms=4, mfc="none", color="tab:red",
            label=f"geospar nodes at t = {time:.2f} s, sag {sag_chain * 1000:.1f} mm")
    ax.plot(first[:, 0], first[:, 1], ":", color="0.6", label="initial shape")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"A sheet of {len(last) - 1} spar elements hanging under gravity")
    ax.legend(loc="upper center", fontsize=8)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=130)


if __name__ == "__main__":
    main()
