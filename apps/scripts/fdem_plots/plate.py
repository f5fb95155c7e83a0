"""The plots of every run: load_displacement.png, damage_map.png and, for a hybrid run,
layout.png."""

import sys

from .figure import save
from .results import KN, MM, MODE_COLOURS, equilibrium_curve

def plot_load_displacement(plt, summary, curve, path):
    fig, ax = plt.subplots(figsize=(8.0, 5.5), constrained_layout=True)
    u = [v * MM for v in curve["gauge_displacement_m"]]
    load = [v * KN for v in curve["load_N"]]
    model = summary["model"]
    ax.plot(u, load, color="#1f77b4", lw=1.8,
            label=(f"{model} model" if model else "model") + ": moving grip's reaction")
    window = summary["equilibrium_window_s"]
    if window and len(curve["load_N"]) > 1 and "load_fixed_grip_N" in curve and "time_s" in curve:
        ax.plot(u, [v * KN for v in curve["load_fixed_grip_N"]], color="#9467bd", lw=0.8,
                alpha=0.7, label="held grip's reaction")
        ue, le = equilibrium_curve(curve, window)
        if ue:
            ax.plot([v * MM for v in ue], [v * KN for v in le], color="black", lw=1.3,
                    label="equilibrium reading (both grips, one transit)")

    peak = summary["peak_load_N"] * KN
    u_peak = summary["displacement_at_peak_m"] * MM
    ax.plot([u_peak], [peak], "o", ms=9, mfc="none", mec="#d62728", mew=2,
            label=f"peak {peak:.2f} kN at {u_peak:.3f} mm")
    eq, u_eq = summary["equilibrium_peak_load_N"], summary["displacement_at_equilibrium_peak_m"]
    if eq is not None and u_eq is not None:
        ax.plot([u_eq * MM], [eq * KN], "s", ms=8, mfc="none", mec="#ff7f0e", mew=2,
                label=f"equilibrium peak {eq * KN:.2f} kN (both grips, one transit)")
    top = max(max(load), peak)
    for key, colour, text in (("test_peak_load_N", "black", "test peak"),
                              ("paper_dem_peak_load_N", "#2ca02c", "paper's DEM peak")):
        value = summary[key]
        if value is not None:
            ax.axhline(value * KN, ls="--", lw=1.3, color=colour, label=f"{text} {value * KN:.2f} kN")
            top = max(top, value * KN)

    ax.set_xlabel("gauge displacement (mm)")
    ax.set_ylabel("load (kN)")
    ax.set_title(summary["scene"])
    ax.set_xlim(left=min(0.0, min(u)))
    ax.set_ylim(bottom=min(0.0, min(load)), top=1.12 * top if top > 0 else None)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", framealpha=0.9)
    save(fig, path)
    plt.close(fig)


def plot_damage_map(plt, summary, bonds, path):
    from matplotlib.gridspec import GridSpec
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, Rectangle

    g = summary["geometry"]
    y0 = g["origin_m"][1] * MM
    width = g["width_m"] * MM
    plates = [tuple(v * MM for v in p) for p in g["plates"]]  # (x0, length, z0, thickness)
    # The specimen's extent: the plate, or both plates of a lap joint.
    x0 = min(p[0] for p in plates)
    z0 = min(p[2] for p in plates)
    length = max(p[0] + p[1] for p in plates) - x0
    thick = max(p[2] + p[3] for p in plates) - z0
    hole_d = g["hole_diameter_m"] * MM
    hx, hy = (c * MM for c in g["hole_center_m"])
    margin = 0.04 * max(length, width)

    # The top view keeps the plate's true shape; the side view stretches z to a readable height.
    fig_w = 11.0
    top_h = min(6.0, max(1.5, 9.6 * (width + 2 * margin) / (length + 2 * margin)))
    side_h = 1.6
    fig = plt.figure(figsize=(fig_w, top_h + side_h + 2.1), constrained_layout=True)
    grid = GridSpec(2, 1, figure=fig, height_ratios=[top_h, side_h])
    top = fig.add_subplot(grid[0])
    side = fig.add_subplot(grid[1], sharex=top)

    outline = dict(fill=False, ec="0.25", lw=1.2, zorder=4)  # above dense damage
    for px, plength, pz, pthick in plates:
        top.add_patch(Rectangle((px, y0), plength, width, **outline))
        side.add_patch(Rectangle((px, pz), plength, pthick, **outline))
    if hole_d > 0:
        top.add_patch(Circle((hx, hy), hole_d / 2, fill=False, ec="0.25", lw=1.2, zorder=4))
        for xe in (hx - hole_d / 2, hx + hole_d / 2):  # the hole's edges seen from the side
            side.plot([xe, xe], [z0, z0 + thick], color="0.45", lw=1.0, ls=":", zorder=1)

    counts = {}
    # The more numerous mode first, so that the rarer one stays visible on top of it.
    n_mode = {m: sum(1 for b in bonds if b["mode"] == m) for m in MODE_COLOURS}
    for mode in sorted(MODE_COLOURS, key=lambda m: -n_mode[m]):
        colour = MODE_COLOURS[mode]
        for inter, marker in ((False, "o"), (True, "^")):
            sel = [b for b in bonds if b["mode"] == mode and b["interlaminar"] == inter]
            counts[(mode, inter)] = len(sel)
            if not sel:
                continue
            xs = [b["x_m"] * MM for b in sel]
            style = dict(s=16 if inter else 12, c=colour, marker=marker, alpha=0.75,
                         linewidths=0, zorder=3)
            top.scatter(xs, [b["y_m"] * MM for b in sel], **style)
            side.scatter(xs, [b["z_m"] * MM for b in sel], **style)

    handles = []
    for mode, colour in MODE_COLOURS.items():
        n_in, n_inter = counts[(mode, False)], counts[(mode, True)]
        label = f"{mode}: {n_in + n_inter}"
        if n_inter:
            label += f" ({n_inter} interlaminar)"
        handles.append(Line2D([], [], ls="none", marker="o", color=colour, label=label))
    n_inter = counts[("tension", True)] + counts[("shear", True)]
    handles.append(Line2D([], [], ls="none", marker="^", color="0.4",
                          label=f"interlaminar: {n_inter}"))

    first = summary["first_break"]
    if first is not None:
        star = dict(marker="*", s=260, c="gold", edgecolors="black", linewidths=1.0, zorder=5)
        top.scatter([first["x_m"] * MM], [first["y_m"] * MM], **star)
        side.scatter([first["x_m"] * MM], [first["z_m"] * MM], **star)
        handles.append(Line2D([], [], ls="none", marker="*", ms=15, mfc="gold", mec="black",
                              label=f"first break: {first['class']} {first['mode']} at "
                                    f"{first['load_N'] * KN:.2f} kN"))

    # The plate(s), and every broken bond even if one lies outside (a wrong origin_m shows).
    xs = [x0, x0 + length] + [b["x_m"] * MM for b in bonds]
    ys = [y0, y0 + width] + [b["y_m"] * MM for b in bonds]
    zs = [z0, z0 + thick] + [b["z_m"] * MM for b in bonds]
    top.set_xlim(min(xs) - margin, max(xs) + margin)
    top.set_ylim(min(ys) - margin, max(ys) + margin)
    top.set_aspect("equal", adjustable="datalim")
    top.set_ylabel("y (mm)")
    top.set_title("top view (x-y)", fontsize=10, loc="left")
    top.tick_params(labelbottom=False)
    zpad = 0.15 * (max(zs) - min(zs))
    side.set_ylim(min(zs) - zpad, max(zs) + zpad)
    side.set_xlabel("x (mm)")
    side.set_ylabel("z (mm)")
    side.set_title("side view (x-z), z stretched", fontsize=10, loc="left")
    for ax in (top, side):
        ax.grid(True, alpha=0.25)
    if not bonds:
        top.text(0.5, 0.5, "no broken bonds", transform=top.transAxes, ha="center", va="center",
                 fontsize=12, color="0.4")

    fig.suptitle(f"{summary['scene']}: {len(bonds)} broken bonds (undeformed positions)")
    # Below the side view, attached to it so that constrained layout makes room for it.
    one_row = sum(len(h.get_label()) + 6 for h in handles) < 130  # fits 11 in at 10 pt
    side.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.45),
                ncol=len(handles) if one_row else 2, frameon=False)
    save(fig, path)
    plt.close(fig)

    tol = 1e-6 * max(length, width)
    outside = [b for b in bonds
               if not (x0 - tol <= b["x_m"] * MM <= x0 + length + tol
                       and y0 - tol <= b["y_m"] * MM <= y0 + width + tol
                       and z0 - tol <= b["z_m"] * MM <= z0 + thick + tol)]
    if outside:
        what = "the plate" if len(plates) == 1 else "the joint"
        print(f"warning: {len(outside)} of {len(bonds)} broken bonds lie outside {what} "
              f"x {x0:g}..{x0 + length:g}, y {y0:g}..{y0 + width:g}, z {z0:g}..{z0 + thick:g} mm; "
              "is geometry.origin_m right?", file=sys.stderr)


def plot_layout(plt, summary, path):
    """Which part of a hybrid plate is which, from above: particles only, the overlap (both
    models), elements only; the hole, the grips' ends and the gauge's span."""
    g, c = summary["geometry"], summary["coupling"]
    x0, y0, _ = g["origin_m"]
    L, W = g["length_m"], g["width_m"]
    fig, ax = plt.subplots(figsize=(10, 2.6 if W < 0.3 * L else 5))
    colours = {"elements": "#c6dbef", "overlap": "#fdae6b", "particles": "#e6550d"}
    ax.add_patch(plt.Rectangle((x0 * MM, y0 * MM), L * MM, W * MM, facecolor=colours["elements"],
                               edgecolor="black", label="elements only"))
    w = c["overlap_width_m"]
    if c["region"] == "band":
        a, b = c["band_x_m"]
        ax.add_patch(plt.Rectangle(((a - w) * MM, y0 * MM), (b - a + 2 * w) * MM, W * MM,
                                   facecolor=colours["overlap"], edgecolor="none",
                                   label=f"overlap ({w * MM:.3g} mm: both models)"))
        ax.add_patch(plt.Rectangle((a * MM, y0 * MM), (b - a) * MM, W * MM,
                                   facecolor=colours["particles"], edgecolor="none",
                                   label="particles only"))
    else:
        cx, cy = c["axis_m"]
        r = c["particle_radius_m"]
        ax.add_patch(plt.Circle((cx * MM, cy * MM), (r + w) * MM, facecolor=colours["overlap"],
                                edgecolor="none", label=f"overlap ({w * MM:.3g} mm: both models)"))
        ax.add_patch(plt.Circle((cx * MM, cy * MM), r * MM, facecolor=colours["particles"],
                                edgecolor="none", label="particles only"))
    if g["hole_diameter_m"] > 0:
        hx, hy = g["hole_center_m"]
        ax.add_patch(plt.Circle((hx * MM, hy * MM), g["hole_diameter_m"] / 2 * MM, facecolor="white",
                                edgecolor="black", label="hole"))
    ax.set_xlim((x0 - 0.02 * L) * MM, (x0 + 1.02 * L) * MM)
    ax.set_ylim((y0 - 0.1 * W) * MM, (y0 + 1.1 * W) * MM)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title(f"{summary['scene']}: the hybrid model's regions (elements of "
                 f"{c['element_size_m'] * MM:.3g} mm at the overlap)")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.35), ncol=4, fontsize=8, frameon=False)
    fig.tight_layout()
    save(fig, path)
    plt.close(fig)


def check_peak(summary, curve):
    """The summary's peak should be the curve's maximum; say so if they disagree."""
    loads = curve["load_N"]
    i = max(range(len(loads)), key=loads.__getitem__)
    peak = summary["peak_load_N"]
    if abs(loads[i] - peak) > 0.005 * max(abs(peak), 1e-12):
        print(f"warning: summary.json peak_load_N = {peak:g} N but the largest load_N in "
              f"load_displacement.csv is {loads[i]:g} N", file=sys.stderr)


