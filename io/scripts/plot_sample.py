#!/usr/bin/python3
"""Plot a prepared soil sample: the discs of one snapshot (default: the first, written
right after preparation) coloured by cluster size, small or large, a line joining the
discs of each cluster, and the porosity
and unit weight of each sample from the run's attributes.
Usage: plot_sample.py RUN.h5 OUT.png [SNAPSHOT_INDEX]"""
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import EllipseCollection, LineCollection  # noqa: E402
import numpy as np  # noqa: E402


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def main(path, out, index):
    with h5py.File(path, "r") as f:
        snaps = f["snapshots/discs"]
        names = sorted(snaps.keys())
        snap = snaps[names[index]]
        x = snap["position"][...]
        r = snap["radius"][...]
        body = snap["body"][...]
        step = int(snap.attrs["step"])
        samples = {k[len("sample."):]: text(v) for k, v in f.attrs.items() if k.startswith("sample.")}
        title = text(f.attrs.get("title", ""))
    # A body's size is its largest disc: large clusters are twice the small ones, so
    # the geometric middle of the smallest and largest body sizes separates them.
    order = np.argsort(body)
    bodies, first = np.unique(body[order], return_index=True)
    size = np.maximum.reduceat(r[order], first)
    threshold = np.sqrt(size.min() * size.max())
    large_body = dict(zip(bodies, size > threshold * (1 + 1e-9)))
    large = np.array([large_body[b] for b in body])
    colours = np.where(large, "#b5651d", "#e8c170")

    fig, ax = plt.subplots(figsize=(8, 6), constrained_layout=True)
    ax.add_collection(EllipseCollection(2 * r, 2 * r, 0, units="xy", offsets=x, transOffset=ax.transData,
                                        facecolors=colours, edgecolors="#4a3520", linewidths=0.2))
    # Each cluster's discs joined by a line through their centres.
    ends = np.split(x[order], first[1:])
    ax.add_collection(LineCollection([e for e in ends if len(e) > 1], colors="#4a3520", linewidths=0.6))
    ax.set_xlim((x[:, 0] - r).min(), (x[:, 0] + r).max())
    ax.set_ylim((x[:, 1] - r).min(), (x[:, 1] + r).max())
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    lines = [f"{title} — step {step}",
             f"{len(bodies)} clusters: {int(np.sum(size <= threshold))} small (light), "
             f"{int(np.sum(size > threshold))} large (dark)"]
    for name, report in samples.items():
        fields = dict(item.split("=", 1) for item in report.split())
        lines.append(f"{name}: {fields['method']}, porosity {float(fields['porosity']):.3f}, "
                     f"unit weight {float(fields['unit_weight_N_per_m3']) / 1e3:.2f} kN/m³")
    ax.set_title("\n".join(lines), fontsize=9)
    fig.savefig(out, dpi=150)


if __name__ == "__main__":
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2], int(sys.argv[3]) if len(sys.argv) == 4 else 0)
