#!/usr/bin/python3
"""Plot the Mohr circles of a geospar calibration (states.csv of `geospar calibrate`):
one circle per biaxial peak, the Mohr–Coulomb envelope τ = c + σ·tan φ fitted by
least squares in the s–t plane (as geospar does), and optionally a target envelope.
Usage: plot_mohr.py STATES.csv OUT.png [TARGET_C_KPA TARGET_PHI_DEG]"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def envelope(sigma1, sigma3):
    s = (sigma1 + sigma3) / 2
    t = (sigma1 - sigma3) / 2
    b, a = np.polyfit(s, t, 1)
    phi = np.arcsin(b)
    return a / np.cos(phi), phi


def main(path, out, target):
    data = np.genfromtxt(path, delimiter=",", names=True)
    sigma3 = np.atleast_1d(data["sigma3_kPa"])
    sigma1 = np.atleast_1d(data["peak_sigma1_kPa"])
    c, phi = envelope(sigma1, sigma3)
    fig, ax = plt.subplots(figsize=(8, 4.5), constrained_layout=True)
    angle = np.linspace(0, np.pi, 200)
    for s1, s3 in zip(sigma1, sigma3):
        centre, radius = (s1 + s3) / 2, (s1 - s3) / 2
        ax.plot(centre + radius * np.cos(angle), radius * np.sin(angle), color="tab:blue", lw=0.8)
    sigma = np.linspace(0, sigma1.max() * 1.05, 50)
    ax.plot(sigma, c + sigma * np.tan(phi), color="tab:red",
            label=f"geospar fit: c = {c:.1f} kPa, φ = {np.degrees(phi):.1f}°")
    if target:
        tc, tphi = target
        ax.plot(sigma, tc + sigma * np.tan(np.radians(tphi)), "k--", label=f"target: c = {tc:g} kPa, φ = {tphi:g}°")
    ax.set_xlabel("σ (kPa)")
    ax.set_ylabel("τ (kPa)")
    ax.set_aspect("equal")
    ax.set_ylim(0, None)
    ax.set_xlim(0, None)
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title(f"Mohr circles of {len(sigma1)} biaxial peaks")
    fig.savefig(out, dpi=150)


if __name__ == "__main__":
    if len(sys.argv) not in (3, 5):
        sys.exit(__doc__)
    target = (float(sys.argv[3]), float(sys.argv[4])) if len(sys.argv) == 5 else None
    main(sys.argv[1], sys.argv[2], target)
