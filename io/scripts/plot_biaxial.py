#!/usr/bin/python3
"""Plot a geospar biaxial test like the paper's Fig. 6: deviator q = σ1 − σ3 and
volumetric strain εv (compression positive) against the axial strain ε1. Several runs
(e.g. confining stresses or samples) go on the same axes.
Usage: plot_biaxial.py OUT.png RUN.h5 [RUN.h5 ...]"""
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(out, runs):
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6, 7), sharex=True, constrained_layout=True)
    for path in runs:
        with h5py.File(path, "r") as f:
            t = f["timeseries"]
            e1 = t["axial_strain"][...]
            q = t["deviator"][...] / 1e3
            ev = t["volumetric_strain"][...]
            sigma3 = float(f.attrs["sigma3"]) / 1e3
        label = f"σ3 = {sigma3:g} kPa ({path.split('/')[-1]})"
        top.plot(100 * e1, q, label=label)
        bottom.plot(100 * e1, 100 * ev, label=label)
    top.set_ylabel("q = σ1 − σ3 (kPa)")
    bottom.set_ylabel("εv (%, compression > 0)")
    bottom.set_xlabel("ε1 (%)")
    top.legend(fontsize=8)
    top.grid(alpha=0.3)
    bottom.grid(alpha=0.3)
    fig.savefig(out, dpi=150)


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2:])
