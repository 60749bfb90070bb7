#!/usr/bin/python3
"""Plot a geospar run: the last snapshot's discs (coloured by speed) and the
kinetic energy and contacts per disc over time. Usage: plot_run.py RUN.h5 OUT.png"""
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
import numpy as np  # noqa: E402


def main(path, out):
    with h5py.File(path, "r") as f:
        snaps = f["snapshots/discs"]
        last = snaps[sorted(snaps.keys())[-1]]
        x = last["position"][...]
        r = last["radius"][...]
        v = np.linalg.norm(last["velocity"][...], axis=1)
        step = int(last.attrs["step"])
        series = f["timeseries"]
        t = series["time"][...]
        ke = series["kinetic_energy"][...]
        z = series["contacts_per_disc"][...]
        title = f.attrs.get("title", "")
        if isinstance(title, bytes):
            title = title.decode()

    fig, (ax, ax_t) = plt.subplots(1, 2, figsize=(12, 5.5), gridspec_kw={"width_ratios": [1.2, 1]})
    discs = EllipseCollection(2 * r, 2 * r, np.zeros_like(r), offsets=x, units="xy",
                              offset_transform=ax.transData, array=v, cmap="viridis")
    ax.add_collection(discs)
    ax.set_xlim(x[:, 0].min() - r.max(), x[:, 0].max() + r.max())
    ax.set_ylim(min(0.0, x[:, 1].min() - r.max()), x[:, 1].max() + 2 * r.max())
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"{len(r)} discs at step {step}")
    fig.colorbar(discs, ax=ax, label="speed [m/s]", shrink=0.8)

    moving = ke > 0
    ax_t.semilogy(t[moving], ke[moving], label="kinetic energy [J/m]")
    ax_t.set_xlabel("time [s]")
    ax_t.set_ylabel("kinetic energy [J/m]")
    ax_z = ax_t.twinx()
    ax_z.plot(t, z, color="tab:orange", label="contacts per disc")
    ax_z.set_ylabel("contacts per disc")
    ax_t.set_title(title or path)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
