"""The lap joint's plots: damage_top.png, damage_side.png, damage_sections.png and
bolt_loads.png."""

import csv
import math
import sys
from pathlib import Path

from .figure import save
from .results import (InputError, INTERLAMINAR_COLOUR, KN, LAP_MARGIN_M, MM, MODE_COLOURS, OUTPUTS,
                      PLATE_COLOURS, PLATE_NAMES, SECTION_TOL, load_summary_json, np)

# --- geometry helpers ----------------------------------------------------------------------------

def nice_floor(value):
    """The largest of 1, 2, 5 times a power of ten that is <= value (value > 0)."""
    p = 10.0 ** math.floor(math.log10(value))
    for m in (5.0, 2.0, 1.0):
        if m * p <= value * (1 + 1e-12):
            return m * p
    return p


def default_magnification(summary, particles):
    """A round factor that draws the largest |u_z| about one plate thickness."""
    uz = float(np.max(np.abs(particles["u"][:, 2])))
    if not math.isfinite(uz) or uz <= 0:
        return 1.0
    return nice_floor(summary["geometry"]["thickness_m"] / uz)


def nearest_ball(points, point_plate, particles):
    """For each point the index of the nearest ball (reference positions) of the same plate."""
    result = np.zeros(len(points), dtype=int)
    for p in (0, 1):
        sel = np.flatnonzero(point_plate == p)
        if sel.size == 0:
            continue
        balls = np.flatnonzero(particles["plate"] == p)
        if balls.size == 0:
            balls = np.arange(len(particles["plate"]))
        ref = particles["x0"][balls]
        try:
            from scipy.spatial import cKDTree
            result[sel] = balls[cKDTree(ref).query(points[sel])[1]]
            continue
        except ImportError:
            pass
        r2 = np.einsum("ij,ij->i", ref, ref)
        chunk = max(1, 4_000_000 // len(ref))
        for i in range(0, sel.size, chunk):
            q = points[sel[i:i + chunk]]
            d2 = r2[None, :] - 2.0 * q @ ref.T  # + |q|^2, the same along each row
            result[sel[i:i + chunk]] = balls[np.argmin(d2, axis=1)]
    return result


def joint_extent(g):
    """x0, x1 of the whole joint and the lap (mm)."""
    lx, ux = [v * MM for v in g["lower_plate_x_m"]], [v * MM for v in g["upper_plate_x_m"]]
    return (min(lx[0], ux[0]), max(lx[1], ux[1]), max(lx[0], ux[0]), min(lx[1], ux[1]))


def plate_boxes(g):
    """(x0, x1, z0, z1) in mm of the lower and the upper plate."""
    t = g["thickness_m"] * MM
    lx, ux = [v * MM for v in g["lower_plate_x_m"]], [v * MM for v in g["upper_plate_x_m"]]
    return ((lx[0], lx[1], 0.0, t), (ux[0], ux[1], t, 2 * t))


def mode_handles(bonds, selection=None):
    from matplotlib.lines import Line2D
    sel = np.ones(len(bonds["mode"]), dtype=bool) if selection is None else selection
    handles = []
    for mode, colour in MODE_COLOURS.items():
        m = sel & (bonds["mode"] == mode)
        label = f"{mode}: {int(m.sum())}"
        n_inter = int((m & bonds["interlaminar"]).sum())
        if n_inter:
            label += f" ({n_inter} interlaminar)"
        handles.append(Line2D([], [], ls="none", marker="o", color=colour, label=label))
    handles.append(Line2D([], [], ls="none", marker="^", color="0.4",
                          label=f"interlaminar: {int((sel & bonds['interlaminar']).sum())}"))
    return handles


# --- damage_top.png ------------------------------------------------------------------------------

def plot_damage_top(plt, data, path):
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, Rectangle

    s, bonds = data["summary"], data["bonds"]
    g = s["geometry"]
    width = g["width_m"] * MM
    x_lo, x_hi, lap0, lap1 = joint_extent(g)
    boxes = plate_boxes(g)
    margin = 0.03 * (x_hi - x_lo)

    fig_w = 12.0
    panel_h = max(1.6, min(4.5, 0.93 * fig_w * (width + 2 * margin) / (x_hi - x_lo + 2 * margin)))
    fig, axes = plt.subplots(2, 1, figsize=(fig_w, 2 * panel_h + 1.9), sharex=True,
                             constrained_layout=True)
    counts = {}
    for ax, p in zip(axes, (1, 0)):  # the upper plate on top, as seen from above
        ax.add_patch(Rectangle((lap0, 0.0), lap1 - lap0, width, fc="0.92", ec="none", zorder=0))
        for q in (0, 1):
            x0, x1 = boxes[q][0], boxes[q][1]
            style = (dict(ec="0.2", lw=1.3, ls="-", zorder=4) if q == p
                     else dict(ec="0.55", lw=1.0, ls="--", zorder=1))
            ax.add_patch(Rectangle((x0, 0.0), x1 - x0, width, fill=False, **style))
        for bx, by in ((c[0] * MM, c[1] * MM) for c in g["bolt_axes_m"]):
            if g["hole_diameter_m"] > 0:
                ax.add_patch(Circle((bx, by), g["hole_diameter_m"] * MM / 2, fill=False, ec="0.2",
                                    lw=1.2, zorder=4))
            if g["washer_diameter_m"] > 0:
                ax.add_patch(Circle((bx, by), g["washer_diameter_m"] * MM / 2, fill=False,
                                    ec="0.35", lw=1.0, ls="--", zorder=4))

        mine = bonds["plate"] == p
        n_mode = {m: int((mine & (bonds["mode"] == m)).sum()) for m in MODE_COLOURS}
        for mode in sorted(MODE_COLOURS, key=lambda m: -n_mode[m]):
            for inter, marker in ((False, "o"), (True, "^")):
                sel = mine & (bonds["mode"] == mode) & (bonds["interlaminar"] == inter)
                if sel.any():
                    ax.scatter(bonds["xyz"][sel, 0] * MM, bonds["xyz"][sel, 1] * MM,
                               s=18 if inter else 10, c=MODE_COLOURS[mode], marker=marker,
                               alpha=0.8, linewidths=0, zorder=3)
        n, n_inter = int(mine.sum()), int((mine & bonds["interlaminar"]).sum())
        counts[p] = (n, n_inter)
        z0, z1 = boxes[p][2], boxes[p][3]
        ax.set_title(f"{PLATE_NAMES[p]} plate (z {z0:g}..{z1:g} mm): {n} broken "
                     f"({n_mode['tension']} tension, {n_mode['shear']} shear), "
                     f"{n_inter} interlaminar", fontsize=10, loc="left")
        if n == 0:  # in this plate's own part, away from the lap
            own = boxes[p][0] if lap0 - boxes[p][0] > boxes[p][1] - lap1 else lap1
            ax.text(0.5 * (own + (lap0 if own == boxes[p][0] else boxes[p][1])), 0.5 * width,
                    "no broken bonds", ha="center", va="center", fontsize=11, color="0.4",
                    zorder=5)
        ax.set_xlim(x_lo - margin, x_hi + margin)
        ax.set_ylim(-margin, width + margin)
        ax.set_aspect("equal", adjustable="box")
        ax.set_ylabel("y (mm)")
        ax.grid(True, alpha=0.25)
    axes[1].set_xlabel("x (mm)")

    handles = mode_handles(bonds)
    handles += [Line2D([], [], color="0.2", lw=1.3, label="this plate"),
                Line2D([], [], color="0.55", lw=1.0, ls="--", label="the other plate"),
                Rectangle((0, 0), 1, 1, fc="0.92", ec="none", label="lap"),
                Line2D([], [], color="0.35", lw=1.0, ls="--", label="washer")]
    axes[1].legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.32),
                   ncol=4, frameon=False, fontsize=9)
    n = len(bonds["mode"])
    fig.suptitle(f"{s['scene']}: {n} broken bonds seen from the top (undeformed positions), "
                 f"peak {s['peak_load_N'] * KN:.2f} kN"
                 + (f" (equilibrium {s['equilibrium_peak_load_N'] * KN:.2f} kN)"
                    if s["equilibrium_peak_load_N"] is not None else ""))
    save(fig, path)
    plt.close(fig)

    by_plate = s["by_plate"]
    if by_plate is not None:
        for p in (0, 1):
            want = (by_plate[PLATE_NAMES[p]]["total"], by_plate[PLATE_NAMES[p]]["interlaminar"])
            if tuple(float(c) for c in counts[p]) != want:
                print(f"warning: broken_bonds.csv has {counts[p][0]} broken bonds "
                      f"({counts[p][1]} interlaminar) in the {PLATE_NAMES[p]} plate, summary.json "
                      f"joint.broken_bonds_by_plate.{PLATE_NAMES[p]} says {want[0]:g} "
                      f"({want[1]:g})", file=sys.stderr)
    outside_plate_warning(s, bonds)


def outside_plate_warning(s, bonds):
    """Warns of broken bonds outside their own plate (the plate column or a key would be off)."""
    g = s["geometry"]
    boxes = plate_boxes(g)
    width = g["width_m"] * MM
    tol = 1e-6 * (boxes[1][1] - boxes[0][0])
    xyz = bonds["xyz"] * MM
    outside = 0
    for p in (0, 1):
        x0, x1, z0, z1 = boxes[p]
        sel = bonds["plate"] == p
        inside = ((xyz[:, 0] >= x0 - tol) & (xyz[:, 0] <= x1 + tol) & (xyz[:, 1] >= -tol)
                  & (xyz[:, 1] <= width + tol) & (xyz[:, 2] >= z0 - tol) & (xyz[:, 2] <= z1 + tol))
        outside += int((sel & ~inside).sum())
    if outside:
        print(f"warning: {outside} of {len(xyz)} broken bonds lie outside the plate that "
              "broken_bonds.csv's plate column gives them", file=sys.stderr)


# --- damage_side.png -----------------------------------------------------------------------------

def draw_balls(ax, xs, zs, radius, colour, **kw):
    """Balls as circles of their true radius (data units: the axes must have equal aspect)."""
    from matplotlib.collections import EllipseCollection
    d = np.full(len(xs), 2.0 * radius)
    ax.add_collection(EllipseCollection(d, d, np.zeros(len(xs)), units="xy",
                                        offsets=np.column_stack([xs, zs]),
                                        transOffset=ax.transData, facecolors=colour, **kw))


def plot_damage_side(plt, data, path, magnify=None, magnify_x=1.0):
    """The side view; magnify scales z displacements (default: default_magnification), magnify_x
    the x ones (default 1: true size, so the plates' slip and the hole's elongation stay to scale
    and only the rotation is exaggerated). Returns (magnify, magnify_x)."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Rectangle

    s, bonds, balls = data["summary"], data["bonds"], data["particles"]
    g = s["geometry"]
    fz = default_magnification(s, balls) if magnify is None else float(magnify)
    fx = float(magnify_x)
    t, radius = g["thickness_m"] * MM, s["radius_m"] * MM
    # Every bolt's axis (x); the close-up is the plane of the first bolt's row.
    axes_x = sorted({round(a[0] * MM, 9) for a in g["bolt_axes_m"]})
    hy = g["bolt_axes_m"][0][1] * MM
    x_lo, x_hi, lap0, lap1 = joint_extent(g)
    boxes = plate_boxes(g)

    scale = np.array([fx, 0.0, fz])
    pos = (balls["x0"] + scale * balls["u"]) * MM
    if len(bonds["mode"]):
        near = nearest_ball(bonds["xyz"], bonds["plate"], balls)
        bond_pos = (bonds["xyz"] + scale * balls["u"][near]) * MM
    else:
        bond_pos = np.zeros((0, 3))
    # The close-up: the balls in the plane of the bolt axis, and the bonds broken there.
    tol = s["radius_m"] * (1 + SECTION_TOL)
    in_plane = np.abs(balls["x0"][:, 1] - hy / MM) <= tol
    bonds_in_plane = np.abs(bonds["xyz"][:, 1] - hy / MM) <= tol
    everything = np.ones(len(pos), dtype=bool)

    def z_limits(x_range, sel):
        xs, zs = pos[sel, 0], pos[sel, 2]
        keep = (xs >= x_range[0]) & (xs <= x_range[1])
        z_lo = min(0.0, float(zs[keep].min()) - radius) if keep.any() else 0.0
        z_hi = max(2 * t, float(zs[keep].max()) + radius) if keep.any() else 2 * t
        pad = 0.08 * (z_hi - z_lo)
        return z_lo - pad, z_hi + pad

    full_x = (min(x_lo, float(pos[:, 0].min()) - radius) - 2.0,
              max(x_hi, float(pos[:, 0].max()) + radius) + 2.0)
    zoom_x = (lap0 - LAP_MARGIN_M * MM, lap1 + LAP_MARGIN_M * MM)
    full_z, zoom_z = z_limits(full_x, everything), z_limits(zoom_x, in_plane)

    # Axes placed in inches (constrained layout misplaces fixed-aspect axes): equal aspect in
    # both panels, except that the whole joint is stretched in z if it would be under 1.1 in tall.
    fig_w, left, right = 12.0, 0.75, 0.25
    aw = fig_w - left - right
    stretch = 1.0
    h_full = aw * (full_z[1] - full_z[0]) / (full_x[1] - full_x[0])
    if h_full < 1.1:
        stretch, h_full = 1.1 / h_full, 1.1
    h_zoom = min(6.0, aw * (zoom_z[1] - zoom_z[0]) / (zoom_x[1] - zoom_x[0]))
    zoom_w = h_zoom * (zoom_x[1] - zoom_x[0]) / (zoom_z[1] - zoom_z[0])
    top, title_h, below, legend_h = 0.5, 0.3, 0.55, 0.75
    fig_h = top + 2 * title_h + h_full + below + h_zoom + below + legend_h
    fig = plt.figure(figsize=(fig_w, fig_h))

    def place(y_top, w, h):  # y_top: inches from the figure's top edge to the axes' top
        x0 = left + (aw - w) / 2
        return fig.add_axes([x0 / fig_w, 1 - (y_top + h) / fig_h, w / fig_w, h / fig_h])

    ax_full = place(top + title_h, aw, h_full)
    ax_zoom = place(top + 2 * title_h + h_full + below, zoom_w, h_zoom)

    for ax, sel, bsel, xr, zr in ((ax_full, everything, np.ones(len(bond_pos), dtype=bool),
                                   full_x, full_z),
                                  (ax_zoom, in_plane, bonds_in_plane, zoom_x, zoom_z)):
        for p in (0, 1):
            x0, x1, z0, z1 = boxes[p]
            ax.add_patch(Rectangle((x0, z0), x1 - x0, z1 - z0, fill=False, ec="0.3", lw=0.9,
                                   ls="--", zorder=3))
            m = sel & (balls["plate"] == p)
            if ax is ax_full and stretch > 1.0:  # circles would be ellipses: draw points
                ax.scatter(pos[m, 0], pos[m, 2], s=3, c=PLATE_COLOURS[p], linewidths=0,
                           alpha=0.6, zorder=2, rasterized=True)
            else:
                draw_balls(ax, pos[m, 0], pos[m, 2], radius, PLATE_COLOURS[p],
                           alpha=0.5 if ax is ax_full else 0.8, linewidths=0, zorder=2)
        for hx in axes_x:
            ax.plot([hx, hx], [0.0, 2 * t], color="black", lw=1.4, ls="-.", zorder=5)
        if bsel.any():
            ax.scatter(bond_pos[bsel, 0], bond_pos[bsel, 2], s=14 if ax is ax_zoom else 8,
                       marker="x", c="black", linewidths=0.8 if ax is ax_zoom else 0.6,
                       zorder=4)
        ax.set_xlim(*xr)
        ax.set_ylim(*zr)
        ax.set_aspect(stretch if ax is ax_full else 1.0, adjustable="box")
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("z (mm)")
        ax.grid(True, alpha=0.25)
    ax_full.set_title("the whole joint, all balls seen along y" +
                      (f", z stretched {stretch:.2f}x" if stretch > 1.0 else ", equal scales"),
                      fontsize=10, loc="left")
    which = ("the first row's bolt axis plane" if len(g["bolt_axes_m"]) > 1
             else "the bolt axis plane")
    ax_zoom.set_title(f"the lap +- {LAP_MARGIN_M * MM:g} mm: the balls within R of {which} "
                      f"y = {hy:g} mm and the bonds broken there", fontsize=10, loc="left")

    handles = [Line2D([], [], ls="none", marker="o", color=PLATE_COLOURS[p], ms=7,
                      label=f"{PLATE_NAMES[p]} plate") for p in (0, 1)]
    handles += [Line2D([], [], ls="none", marker="x", color="black",
                       label=f"broken bond ({len(bond_pos)} in all), moved as its nearest ball"),
                Line2D([], [], color="0.3", lw=0.9, ls="--", label="undeformed plates"),
                Line2D([], [], color="black", lw=1.4, ls="-.",
                       label="bolt axes (undeformed)" if len(axes_x) > 1
                       else "bolt axis (undeformed)")]
    fig.legend(handles=handles, loc="lower center", bbox_to_anchor=(0.5, 0.1 / fig_h), ncol=3,
               frameon=False, fontsize=9)
    tilt = s["tilt_final_deg"]
    x_text = "true size" if fx == 1.0 else f"x {fx:g}"
    fig.suptitle(f"{s['scene']}: side view (x-z) of the deformed joint at the end of the run, "
                 f"z displacements x {fz:g}, x displacements {x_text}"
                 + (f"; bolt tilt {tilt:.2f} deg" if tilt is not None else ""),
                 y=1 - 0.15 / fig_h, va="top")
    save(fig, path)
    plt.close(fig)
    return fz, fx


# --- damage_sections.png -------------------------------------------------------------------------

def section_bonds(bonds, cut):
    """The broken bonds a cut holds, as fdem counted them (summary.json's rows of
    broken_bonds.csv): a mask over the bonds; InputError for a row past the file's end."""
    n = len(bonds["interlaminar"])
    if any(k >= n for k in cut["rows"]):
        raise InputError(f"summary.json's section at {cut['at_m']:g} m names row "
                         f"{max(cut['rows'])} of broken_bonds.csv, which has {n}")
    sel = np.zeros(n, dtype=bool)
    sel[cut["rows"]] = True
    return sel


def hole_chords(holes, at_mm, hole_r, cut_axis):
    """The holes a section cut crosses (the plane coordinate[cut_axis] = at_mm, mm): for each,
    its centre along the cut and half its chord."""
    for centre in holes:
        d = at_mm - centre[cut_axis]
        if abs(d) < hole_r:
            yield centre[1 - cut_axis], math.sqrt(hole_r ** 2 - d ** 2)


def plot_damage_sections(plt, data, path):
    from matplotlib.lines import Line2D

    s, bonds, balls = data["summary"], data["bonds"], data["particles"]
    g = s["geometry"]
    radius_m = s["radius_m"]
    radius, t, width = radius_m * MM, g["thickness_m"] * MM, g["width_m"] * MM
    hole_r = g["hole_diameter_m"] * MM / 2
    holes = [(a[0] * MM, a[1] * MM) for a in g["bolt_axes_m"]]
    _, _, lap0, lap1 = joint_extent(g)
    boxes = plate_boxes(g)
    x_range = (lap0 - LAP_MARGIN_M * MM, lap1 + LAP_MARGIN_M * MM)
    rows = [(kind, s[kind]) for kind in ("longitudinal", "transverse") if s[kind]]
    ncols = max([len(cuts) for _, cuts in rows], default=1)
    z_range = (-0.12 * 2 * t, 2 * t * 1.12)
    panel_w = 4.6
    heights = [panel_w * (z_range[1] - z_range[0]) /
               ((x_range[1] - x_range[0]) if kind == "longitudinal" else width * 1.08)
               for kind, _ in rows] or [1.0]
    fig = plt.figure(figsize=(max(9.5, panel_w * ncols + 0.6),
                              sum(heights) + 0.75 * len(rows) + 1.5),
                     constrained_layout=True)
    # A last row for the legend (matplotlib 3.6's constrained layout ignores figure legends).
    grid = fig.add_gridspec(len(heights) + 1, ncols, height_ratios=heights + [0.35])
    for r, (kind, cuts) in enumerate(rows):
        axis = 1 if kind == "longitudinal" else 0  # the coordinate fixed by the cut
        for c, cut in enumerate(cuts):
            ax = fig.add_subplot(grid[r, c])
            at = cut["at_m"]
            b_sel = section_bonds(bonds, cut)
            n, n_inter = int(cut["broken"]), int(cut["interlaminar"])
            near = np.abs(balls["x0"][:, axis] - at) <= radius_m * (1 + SECTION_TOL)
            h = 0 if axis == 1 else 1  # the horizontal coordinate of the panel: x or y
            for p in (0, 1):
                m = near & (balls["plate"] == p)
                draw_balls(ax, balls["x0"][m, h] * MM, balls["x0"][m, 2] * MM, radius,
                           ("0.86", "0.74")[p], edgecolors="0.5", linewidths=0.4, zorder=1)
            at_mm = at * MM
            if axis == 1:  # x-z: both plates where they are, the hole's chord, the bolt axis
                for x0, x1, z0, z1 in boxes:
                    ax.plot([x0, x1, x1, x0, x0], [z0, z0, z1, z1, z0], color="0.35", lw=0.8,
                            zorder=2)
                for hx, half in hole_chords(holes, at_mm, hole_r, 1):
                    for xe in (hx - half, hx + half):
                        ax.plot([xe, xe], [0.0, 2 * t], color="0.35", lw=0.8, ls=":", zorder=2)
                    ax.plot([hx, hx], [0.0, 2 * t], color="black", lw=1.0, ls="-.", zorder=2)
                ax.set_xlim(*x_range)
                ax.set_xlabel("x (mm)")
                label = f"longitudinal y = {at_mm:.4g} mm"
            else:  # y-z: the plates present at this x, the hole's chord
                for x0, x1, z0, z1 in boxes:
                    if x0 <= at_mm <= x1:
                        ax.plot([0, width, width, 0, 0], [z0, z0, z1, z1, z0], color="0.35",
                                lw=0.8, zorder=2)
                for hy, half in hole_chords(holes, at_mm, hole_r, 0):
                    for ye in (hy - half, hy + half):
                        ax.plot([ye, ye], [0.0, 2 * t], color="0.35", lw=0.8, ls=":", zorder=2)
                ax.set_xlim(-0.04 * width, 1.04 * width)
                ax.set_xlabel("y (mm)")
                off = min((at_mm - hx for hx, _ in holes), key=abs)  # from the nearest axis
                label = f"transverse x = {at_mm:.4g} mm " + (
                    "(the bolt axis)" if abs(off) < 1e-6 * width
                    else f"(bolt axis {'+' if off > 0 else '-'} {abs(off):.3g} mm)")
            intra = b_sel & ~bonds["interlaminar"]
            inter = b_sel & bonds["interlaminar"]
            if intra.any():
                ax.scatter(bonds["xyz"][intra, h] * MM, bonds["xyz"][intra, 2] * MM, s=16,
                           marker="x", c="black", linewidths=0.9, zorder=3)
            if inter.any():
                ax.scatter(bonds["xyz"][inter, h] * MM, bonds["xyz"][inter, 2] * MM, s=46,
                           marker="D", c=INTERLAMINAR_COLOUR, edgecolors="black",
                           linewidths=0.6, zorder=4)
            title = f"{label}\n{n} broken, {n_inter} interlaminar"
            ax.set_title(title, fontsize=9.5, loc="left")
            ax.set_ylim(*z_range)
            ax.set_aspect("equal", adjustable="box")
            ax.set_ylabel("z (mm)")
            ax.axhline(t, color="0.35", lw=0.5, ls="--", zorder=0)
    if not rows:
        ax = fig.add_subplot(grid[0, 0])
        ax.axis("off")
        ax.text(0.5, 0.5, "no section cuts in summary.json joint.sections", ha="center",
                va="center", fontsize=11, color="0.4")
    handles = [Line2D([], [], ls="none", marker="o", mfc="0.86", mec="0.5", ms=8,
                      label="lower plate ball"),
               Line2D([], [], ls="none", marker="o", mfc="0.74", mec="0.5", ms=8,
                      label="upper plate ball"),
               Line2D([], [], ls="none", marker="x", color="black", ms=7,
                      label="broken bond, intralaminar"),
               Line2D([], [], ls="none", marker="D", mfc=INTERLAMINAR_COLOUR, mec="black", ms=7,
                      label="broken bond, interlaminar (delamination)")]
    legend_ax = fig.add_subplot(grid[-1, :])
    legend_ax.axis("off")
    legend_ax.legend(handles=handles, loc="center", ncol=4, frameon=False, fontsize=9)
    fig.suptitle(f"{s['scene']}: section cuts, balls and broken bonds within R = {radius:.3g} mm "
                 "of the cut (undeformed positions)")
    save(fig, path)
    plt.close(fig)


# --- all of them ---------------------------------------------------------------------------------

# --- bolt_loads.png -------------------------------------------------------------------------------

def plot_bolt_loads(plt, results_dir, path):
    """Each bolt's load (bolt_loads.csv) against the grip displacement, with the spring estimate's
    share of the bolts' total as dashed lines (summary.json joint.bolt_loads); False without the
    CSV (a run made before fdem wrote it)."""
    d = Path(results_dir)
    if not (d / "bolt_loads.csv").is_file():
        return False
    with open(d / "bolt_loads.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return False
    bolts = [c for c in rows[0] if c.startswith("bolt_")]
    u = [1e3 * float(r["grip_displacement_m"]) for r in rows]
    loads = {b: [1e-3 * float(r[b]) for r in rows] for b in bolts}
    total = [sum(loads[b][i] for b in bolts) for i in range(len(rows))]
    estimate = load_summary_json(d / "summary.json").get("joint", {}).get(
        "bolt_loads", {}).get("spring_estimate_shares", [])
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for k, b in enumerate(bolts):
        line, = ax.plot(u, loads[b], lw=1.2, label=f"bolt {k}")
        if k < len(estimate) and len(bolts) > 1:
            ax.plot(u, [estimate[k] * t for t in total], ls="--", lw=0.8, color=line.get_color())
    ax.set_xlabel("grip displacement (mm)")
    ax.set_ylabel("bolt load (kN)")
    ax.set_title("each bolt's load" + (" (dashed: the spring estimate's share of their sum)"
                                       if len(bolts) > 1 else ""), fontsize=9)
    ax.legend(fontsize=8)
    save(fig, path)
    return True


def plot_all(plt, data, results_dir, magnify=None, magnify_x=1.0):
    """Writes the joint PNGs into results_dir (bolt_loads.png where bolt_loads.csv is); returns
    their paths."""
    d = Path(results_dir)
    paths = [d / name for name in OUTPUTS]
    plot_damage_top(plt, data, paths[0])
    plot_damage_side(plt, data, paths[1], magnify, magnify_x)
    plot_damage_sections(plt, data, paths[2])
    if plot_bolt_loads(plt, d, d / "bolt_loads.png"):
        paths.append(d / "bolt_loads.png")
    return paths

