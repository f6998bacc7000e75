#!/usr/bin/python3
"""Pareto plot of `sw-bench trade --json`: frame time against error, one panel per volume and
view (docs/speed-vs-accuracy.md, "reading the plot").

Each panel has every setting of its group as a point (x: median frame time in ms, log scale;
y: masked PSNR in dB against the reference ray caster, higher is better), shear-warp's default
ringed, the peers (VolPack, VTK) as distinct markers, and the group's Pareto front (the JSON's
"pareto" indices) joined by a step line. Dashed beside it, the fronts of shear-warp's
post-classified and pre-integrated settings each on its own (issue 11 asks whether
pre-integration's front is the better one): where the orange line lies above the blue one at
the same time, pre-integration buys more accuracy for that time. Uses Debian's python3-matplotlib without a display
(the Agg backend).

    /usr/bin/python3 tools/plot_trade.py trade.json trade.png
"""

import argparse
import math

import plot_json
from plot_json import fail

NULL_FORMATTER = []  # matplotlib is imported in main(), so that a missing one is one clear line
PEER_MARKERS = {"volpack-luminance": "s", "volpack-rgb": "D", "vtk-fixed-point": "^"}


def load(path):
    return plot_json.load(path, ("settings", "pareto"), "sw-bench trade's JSON")


def groups_of(data):
    """(volume, view) -> list of (index, setting), in the order the rows came."""
    groups = {}
    for index, setting in enumerate(data["settings"]):
        groups.setdefault((setting["volume"], setting["view"]), []).append((index, setting))
    return groups


def is_default(setting):
    knobs = setting["knobs"]
    return knobs.get("renderer") == "shearwarp" and all(
        knobs.get(k) == v for k, v in DEFAULT_KNOBS.items())


DEFAULT_KNOBS = {"quality": "1", "interp": "bilinear", "opacity-correction": "ray",
                 "early-termination": "0.99", "format": "none", "luminance": "auto",
                 "classification": "post", "slice-samples": "auto"}


def plottable(setting):
    return setting["psnr_masked"] is not None and setting["frame_ms"] > 0


def own_front(points):
    """The Pareto front of (ms, dB) points alone: lower time, higher PSNR; sorted by time."""
    front = []
    for ms, db in sorted(points, key=lambda p: (p[0], -p[1])):
        if not front or db > front[-1][1]:
            front.append((ms, db))
    return front


def classification_of(setting):
    knobs = setting["knobs"]
    if knobs.get("renderer", "shearwarp") != "shearwarp":
        return None
    return knobs.get("classification", "post")


def draw_panel(axes, title, rows, front):
    for index, s in rows:
        if not plottable(s):
            continue
        renderer = s["knobs"].get("renderer", "shearwarp")
        marker = PEER_MARKERS.get(renderer, "o")
        pre = s["knobs"].get("classification") == "preintegrated"
        colour = "tab:red" if renderer != "shearwarp" else ("tab:orange" if pre else "tab:blue")
        label = renderer if renderer != "shearwarp" else ("pre-integrated" if pre else None)
        axes.scatter(s["frame_ms"], s["psnr_masked"], marker=marker, color=colour, s=22,
                     zorder=3, label=label)
        if is_default(s):
            axes.scatter(s["frame_ms"], s["psnr_masked"], s=90, facecolors="none",
                         edgecolors="black", zorder=4, label="shear-warp default")
    on_front = sorted((s["frame_ms"], s["psnr_masked"]) for i, s in rows
                      if i in front and plottable(s))
    if on_front:
        xs, ys = zip(*on_front)
        axes.step(xs, ys, where="post", color="tab:green", linewidth=1, zorder=2,
                  label="Pareto front")
    for kind, colour in (("post", "tab:blue"), ("preintegrated", "tab:orange")):
        own = own_front([(s["frame_ms"], s["psnr_masked"]) for _, s in rows
                         if plottable(s) and classification_of(s) == kind])
        if own:
            xs, ys = zip(*own)
            axes.step(xs, ys, where="post", color=colour, linewidth=0.8, linestyle="--",
                      zorder=1, label=f"{'post' if kind == 'post' else 'pre-integrated'} front")
    axes.set_xscale("log")
    # Narrow panels (a few peers) would otherwise label every minor tick on top of each other.
    axes.xaxis.set_minor_formatter(NULL_FORMATTER[0])
    axes.set_title(title, fontsize=8)
    axes.tick_params(labelsize=7)
    axes.grid(True, which="both", linewidth=0.3)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("json", help="sw-bench trade --json output")
    parser.add_argument("png", help="where to write the plot")
    args = parser.parse_args()
    data = load(args.json)
    plt = plot_json.pyplot()
    from matplotlib.ticker import NullFormatter
    NULL_FORMATTER.append(NullFormatter())
    groups = groups_of(data)
    if not groups:
        fail(f"{args.json}: no settings")
    front = set(data["pareto"])
    columns = min(4, len(groups))
    rows = math.ceil(len(groups) / columns)
    figure, grid = plt.subplots(rows, columns, figsize=(3.2 * columns, 2.6 * rows), squeeze=False)
    for n, ((volume, view), settings) in enumerate(groups.items()):
        draw_panel(grid[n // columns][n % columns], f"{volume.split('/')[-1]}, {view}", settings,
                   front)
    for n in range(len(groups), rows * columns):
        grid[n // columns][n % columns].axis("off")
    handles, labels = {}, []
    for axes in grid.flat:
        for handle, label in zip(*axes.get_legend_handles_labels()):
            handles.setdefault(label, handle)
    figure.legend(handles.values(), handles.keys(), loc="upper center", ncol=len(handles),
                  fontsize=7)
    figure.supxlabel("median frame ms (log)", fontsize=8)
    figure.supylabel("masked PSNR against the reference, dB", fontsize=8)
    figure.tight_layout(rect=(0, 0, 1, 0.97))
    figure.savefig(args.png, dpi=110)
    print(f"plot_trade.py: {args.png}")


if __name__ == "__main__":
    main()
