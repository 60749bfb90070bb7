#!/usr/bin/python3
"""Plot a geosynthetic pull-out run (the sheet named "sheet") in three figures:
PREFIX-tension.png, the pull-out tension against the head displacement, with T_peak
(the largest moving mean of T, drawn over its window), the raw T_max, where the pull
ended, and the analytic estimate when the run gives one (its ratio to T_peak); PREFIX-profile.png, the tension along the
sheet at several head displacements; PREFIX-columns.png, the soil of the first and
last snapshots with its clusters coloured by the vertical column they start in; PREFIX-mechanisms.png (when the run
has them), the mechanisms at T_peak against their estimates: each run-out face's shear against (γH + q)·L·tan δ, the
legs' shear against the estimate's legs term, the components' sum and the restated estimate against T_peak; the lip's
tension ratio against e^(θ·tan δ), each leg's K against the assumed one, the mobilised friction against tan δ.
Prints the soil displacement in the anchoring zone as a fraction of the head's.
Root attributes read when present (strings, metres or N/m): pullout.T_peak_N_per_m,
pullout.head_displacement_at_T_peak_m, pullout.peak_window_m, pullout.pull_end, pullout.pulled_m,
pullout.head_angle_rad (the pull's β: T is drawn against the head's displacement along the pull), pullout.analytic_N_per_m,
pullout.analytic_source, pullout.analytic_with_bend_gain_N_per_m, pullout.profile_displacements (comma-separated),
pullout.column_width, pullout.zone_x0, pullout.zone_x1, pullout.zone_y0, pullout.zone_y1, pullout.analytic_legs_N_per_m,
pullout.tan_delta, pullout.shape and pullout.mechanisms.* (io/output/README.md).
Usage: plot_pullout.py RUN.h5 PREFIX"""
import io
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
import numpy as np  # noqa: E402
from PIL import Image  # noqa: E402

SHEET = "sheet"
COLUMN_COLOURS = ("#e8c170", "#6b4423")  # sand, dark brown
FALLBACK_PROFILES = 6


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def snapshot_groups(f, entity):
    group = f["snapshots"][entity]
    return [group[name] for name in sorted(group.keys())]


def discs(snap):
    return snap["position"][...], snap["radius"][...], snap["body"][...]


def head_chain(nodes):
    """The chain gid of the sheet: the chain holding the lowest node gid, its head."""
    return nodes["chain"][...][np.argmin(nodes["gid"][...])]


def sheet_nodes(snap):
    """Positions of the sheet's nodes, by gid from the head."""
    mine = snap["chain"][...] == head_chain(snap)
    return snap["position"][...][mine][np.argsort(snap["gid"][...][mine])]


def sheet_elements(snap, chain_gid):
    """Midpoints and tensions of one chain's elements, ordered by gid from the head."""
    mine = snap["chain"][...] == chain_gid
    order = np.argsort(snap["gid"][...][mine])
    return snap["position"][...][mine][order], snap["tension"][...][mine][order]


def centroids(x, body):
    """Body gids and the mean position of each body's discs."""
    bodies, index = np.unique(body, return_inverse=True)
    count = np.bincount(index)
    centre = np.column_stack([np.bincount(index, weights=x[:, k]) / count for k in range(2)])
    return bodies, centre


def pulled(f):
    """The head's displacement along the pull (−cos β, sin β) at every row, m: prescribed, so it never decreases."""
    series = f["timeseries"]
    head = np.column_stack([series[f"{SHEET}.head_x"][...], series[f"{SHEET}.head_y"][...]])
    beta = float(text(f.attrs.get("pullout.head_angle_rad", "0")))
    return (head - head[0]) @ np.array([-np.cos(beta), np.sin(beta)])


def plot_tension(f, out):
    series = f["timeseries"]
    tension = series[f"{SHEET}.pull_tension"][...] / 1e3
    u = pulled(f) * 1e3
    fig, ax = plt.subplots(figsize=(7, 5), constrained_layout=True)
    ax.plot(u, tension, color="tab:blue", label="DEM")
    peak = np.argmax(tension)
    ax.plot(u[peak], tension[peak], "o", color="tab:red",
            label=f"T_max = {tension[peak]:.2f} kN/m at u = {u[peak]:.2f} mm (the highest row)")
    t_peak = float(text(f.attrs.get("pullout.T_peak_N_per_m", "nan"))) / 1e3
    if np.isfinite(t_peak):
        middle = float(text(f.attrs["pullout.head_displacement_at_T_peak_m"])) * 1e3
        half = float(text(f.attrs["pullout.peak_window_m"])) * 1e3 / 2
        ax.plot([middle - half, middle + half], [t_peak, t_peak], "-", color="tab:orange", linewidth=3,
                label=f"T_peak = {t_peak:.2f} kN/m: the largest mean over {2 * half:.3g} mm, about u = {middle:.2f} mm")
        end = float(text(f.attrs["pullout.pulled_m"])) * 1e3
        ended = ("peak passed" if text(f.attrs["pullout.pull_end"]) == "peak"
                 else "cap reached before the peak was passed")
        ax.axvline(end, color="tab:gray", linestyle="-.", linewidth=1, label=f"{ended} at u = {end:.1f} mm")
    analytic = float("nan")
    if "pullout.analytic_N_per_m" in f.attrs:
        analytic = float(text(f.attrs["pullout.analytic_N_per_m"])) / 1e3
        label = text(f.attrs.get("pullout.analytic_source", "analytic"))
        ratio = f" (T_peak / it = {t_peak / analytic:.3f})" if np.isfinite(t_peak) else ""
        ax.axhline(analytic, color="black", linestyle="--", linewidth=1,
                   label=f"{label}: {analytic:.2f} kN/m{ratio}")
    bent = float(text(f.attrs.get("pullout.analytic_with_bend_gain_N_per_m", "nan"))) / 1e3
    if np.isfinite(bent) and bent != analytic:
        ax.axhline(bent, color="black", linestyle=":", linewidth=1,
                   label=f"with the bend gain at the trench lip: {bent:.2f} kN/m")
    ax.set_xlabel("head displacement along the pull u (mm)")
    ax.set_ylabel("pull-out tension T (kN/m)")
    ax.set_ylim(bottom=0)
    # Below the axes: inside, it can hide the curve (a peak at the end of a pull).
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), fontsize=8, frameon=False)
    ax.set_title(text(f.attrs.get("title", "")), fontsize=9)
    fig.savefig(out, dpi=150)
    plt.close(fig)


def plot_mechanisms(f, out):
    """The mechanisms at T_peak (means over its window) beside their estimates: forces left, ratios right."""
    def value(key, scale=1.0):
        return float(text(f.attrs[key])) * scale
    m = "pullout.mechanisms."
    kN = 1e-3
    face = value(m + "face_estimate_N_per_m", kN)
    forces = [("upper face", value(m + "upper_face_resistance_N_per_m", kN), face),
              ("lower face", value(m + "lower_face_resistance_N_per_m", kN), face)]
    trench = text(f.attrs.get("pullout.shape", "runout")) != "runout"
    if trench:
        forces.append(("legs", value(m + "near_leg_resistance_N_per_m", kN) + value(m + "far_leg_resistance_N_per_m", kN),
                       value("pullout.analytic_legs_N_per_m", kN)))
    t_peak = value("pullout.T_peak_N_per_m", kN)
    forces += [("components' sum", value(m + "components_sum_N_per_m", kN), t_peak),
               ("restated estimate", value(m + "restated_N_per_m", kN), t_peak),
               ("front wall on cover", value(m + "front_wall_on_cover_N_per_m", kN), float("nan"))]
    ratios = [("mobilised friction", value(m + "mobilised_friction"), value("pullout.tan_delta"))]
    if trench:
        ratios += [("lip tension ratio", value(m + "lip_ratio"), value(m + "lip_gain_estimate")),
                   ("near leg K", value(m + "near_leg_K"), value(m + "assumed_leg_K"))]
        if value(m + "far_leg_normal_N_per_m") != 0.0:
            ratios.append(("far leg K", value(m + "far_leg_K"), value(m + "assumed_leg_K")))
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2), gridspec_kw={"width_ratios": [len(forces), len(ratios) + 1]})
    for ax, rows, unit in ((axes[0], forces, "kN/m"), (axes[1], ratios, "")):
        x = np.arange(len(rows))
        ax.bar(x - 0.2, [r[1] for r in rows], width=0.4, color="tab:blue", label="measured at T_peak")
        ax.bar(x + 0.2, [r[2] for r in rows], width=0.4, color="lightgray", edgecolor="black",
               label="estimate (T_peak for the sums)")
        ax.set_xticks(x)
        ax.set_xticklabels([r[0] for r in rows], rotation=25, ha="right", fontsize=8)
        ax.set_ylabel(unit)
        ax.grid(True, axis="y", alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[0].set_title(f"T_peak = {t_peak:.3f} kN/m; components' sum / T_peak = "
                      f"{value(m + 'components_sum_over_T_peak'):.3f}", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=150)
    plt.close(fig)


def profile_choice(f, displacement):
    """Indices of the snapshots to draw: the closest to each requested displacement, and the last."""
    if "pullout.profile_displacements" in f.attrs:
        wanted = [float(d) for d in text(f.attrs["pullout.profile_displacements"]).split(",")]
        chosen = {int(np.argmin(np.abs(displacement - d))) for d in wanted}
    else:
        count = min(FALLBACK_PROFILES, len(displacement))
        chosen = set(np.linspace(0, len(displacement) - 1, count).round().astype(int))
    return sorted(chosen | {len(displacement) - 1})


def plot_profile(f, nodes, displacement, out):
    elements = snapshot_groups(f, "sheet_elements")
    chain_gid = head_chain(nodes[0])
    chosen = profile_choice(f, displacement)
    colours = plt.cm.viridis(np.linspace(0, 0.9, len(chosen)))
    fig, ax = plt.subplots(figsize=(7, 5), constrained_layout=True)
    for colour, i in zip(colours, chosen):
        middle, tension = sheet_elements(elements[i], chain_gid)
        head = sheet_nodes(nodes[i])[0]
        steps = np.linalg.norm(np.diff(np.vstack([head, middle]), axis=0), axis=1)
        ax.plot(np.cumsum(steps), tension / 1e3, color=colour, marker=".",
                label=f"u = {displacement[i] * 1e3:.2f} mm (step {int(elements[i].attrs['step'])})")
    ax.set_xlabel("distance along the sheet from the head (m)")
    ax.set_ylabel("tension (kN/m)")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=8)
    ax.set_title("tension along the sheet", fontsize=9)
    fig.savefig(out, dpi=150)
    plt.close(fig)


def plot_columns(f, first, last, nodes, displacement, out):
    x0, r0, body0 = discs(first)
    left, right = (x0[:, 0] - r0).min(), (x0[:, 0] + r0).max()
    bottom, top = (x0[:, 1] - r0).min(), (x0[:, 1] + r0).max()
    width = float(text(f.attrs.get("pullout.column_width", (right - left) / 20)))
    bodies, centre = centroids(x0, body0)
    colour_of = dict(zip(bodies, np.floor((centre[:, 0] - left) / width).astype(int) % 2))
    sheets = [sheet_nodes(nodes[0]), sheet_nodes(nodes[-1])]
    xmin = min(left, *(s[:, 0].min() for s in sheets))
    xmax = max(right, *(s[:, 0].max() for s in sheets))

    # Panels stacked, 10 inches wide, when the box is wide; side by side otherwise.
    aspect = (top - bottom) / (xmax - xmin)
    wide = aspect < 1 / 1.5
    fig, axes = plt.subplots(2 if wide else 1, 1 if wide else 2, constrained_layout=True,
                             figsize=(10, 2 * (10 * aspect + 0.8)) if wide else (12, 6 * aspect + 1))
    titles = ["initial", f"after pull-out, u = {displacement[-1] * 1e3:.2f} mm"]
    for ax, snap, sheet, title in zip(axes, (first, last), sheets, titles):
        x, r, body = discs(snap)
        colours = [COLUMN_COLOURS[colour_of[b]] for b in body]
        ax.add_collection(EllipseCollection(2 * r, 2 * r, 0, units="xy", offsets=x, offset_transform=ax.transData,
                                            facecolors=colours, edgecolors="none"))
        ax.plot(sheet[:, 0], sheet[:, 1], color="tab:blue", linewidth=2.5, solid_capstyle="butt")
        ax.set_xlim(xmin, xmax)
        ax.set_ylim(bottom, top)
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_title(f"{title} (step {int(snap.attrs['step'])})", fontsize=9)
    # Thousands of discs in two colours: a small raster with a 32-colour palette (octree: the sheet keeps its colour) keeps the file small.
    raster = io.BytesIO()
    fig.savefig(raster, dpi=90, format="png")
    plt.close(fig)
    Image.open(raster).convert("RGB").quantize(colors=32, method=Image.Quantize.FASTOCTREE).save(out, optimize=True)


def zone_ratio(f, first, last, head_displacement):
    """Mean displacement of the bodies starting in the anchoring zone over the head's."""
    bodies0, centre0 = centroids(first["position"][...], first["body"][...])
    bodies1, centre1 = centroids(last["position"][...], last["body"][...])
    _, i0, i1 = np.intersect1d(bodies0, bodies1, return_indices=True)
    start = centre0[i0]
    moved = np.linalg.norm(centre1[i1] - start, axis=1)
    if "pullout.zone_x0" in f.attrs:
        x0, x1, y0, y1 = (float(text(f.attrs[f"pullout.zone_{k}"])) for k in ("x0", "x1", "y0", "y1"))
        inside = (start[:, 0] >= x0) & (start[:, 0] <= x1) & (start[:, 1] >= y0) & (start[:, 1] <= y1)
        moved = moved[inside]
    return moved.mean() / head_displacement if head_displacement > 0 and len(moved) else float("nan")


def main(path, prefix):
    outs = {name: f"{prefix}-{name}.png" for name in ("tension", "profile", "columns", "mechanisms")}
    with h5py.File(path, "r") as f:
        disc_snaps = snapshot_groups(f, "discs")
        nodes = snapshot_groups(f, "sheet_nodes")
        head0 = sheet_nodes(nodes[0])[0]
        displacement = np.array([np.linalg.norm(sheet_nodes(n)[0] - head0) for n in nodes])
        plot_tension(f, outs["tension"])
        plot_profile(f, nodes, displacement, outs["profile"])
        plot_columns(f, disc_snaps[0], disc_snaps[-1], nodes, displacement, outs["columns"])
        ratio = zone_ratio(f, disc_snaps[0], disc_snaps[-1], displacement[-1])
        mechanisms = "pullout.mechanisms.components_sum_N_per_m" in f.attrs
        if mechanisms:
            plot_mechanisms(f, outs["mechanisms"])
    print(f"trench_soil_displacement_ratio={ratio:.6g} head_displacement_m={displacement[-1]:.6g} "
          f"tension_png={outs['tension']} profile_png={outs['profile']} columns_png={outs['columns']}"
          + (f" mechanisms_png={outs['mechanisms']}" if mechanisms else ""))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
