#!/usr/bin/python3
"""One chart of `sw-bench paper` from its figure's JSON (docs/benchmarks.md, "The paper's
experiments"; the JSON's fields: tools/sw-bench/paper_report.h).

    /usr/bin/python3 tools/plot_paper.py fig9.json fig9.png

Figs. 6-8: stacked bars of the stages per rank count, the paper's machine beside them; Table 1:
frames per second, the paper's three machines and ours; Fig. 9: total (slowest rank) and mean
compositing against ranks, solid and dotted as in the paper, per partition; Fig. 10: encode,
transfer at 100 Mbit/s and decode stacked per codec; Fig. 11: frame time against output size;
stereo and pipelining: frames per second per configuration or depth. Uses Debian's
python3-matplotlib without a display (the Agg backend); without matplotlib it says so in one
line and exits 1 (sw-bench paper then writes the JSON and the table alone).
"""

import argparse

import plot_json
from plot_json import fail

STAGES = [("composite_ms", "composite"), ("gather_ms", "gather"), ("encode_ms", "encode"),
          ("transfer_ms", "transfer"), ("decode_ms", "decode"), ("warp_ms", "warp / draw")]


def load(path):
    return plot_json.load(path, ("figure", "title", "rows"), "a sw-bench paper figure")


def number(row, key):
    value = row.get(key)
    return value if isinstance(value, (int, float)) and not isinstance(value, bool) else None


def plot_stages(axes, rows):
    labels = [f"{r['ranks']}" + (" (paper)" if r.get("oversubscribed") == "paper" else
                                 " (over)" if r.get("oversubscribed") is True else "")
              for r in rows]
    bottoms = [0.0] * len(rows)
    for key, name in STAGES:
        heights = [number(r, key) or 0.0 for r in rows]
        axes.bar(labels, heights, bottom=bottoms, label=name)
        bottoms = [b + h for b, h in zip(bottoms, heights)]
    rest = [max(0.0, (number(r, "frame_ms") or 0.0) - b) for r, b in zip(rows, bottoms)]
    axes.bar(labels, rest, bottom=bottoms, label="rest of the frame", color="lightgrey")
    axes.set_xlabel("ranks (paper: processes)")
    axes.set_ylabel("ms per frame")
    axes.legend(fontsize=7)


def plot_table1(axes, rows):
    labels = [f"{r['machine']}\n{r['paper_processes']} proc." for r in rows]
    axes.bar(labels, [r["paper"] for r in rows], label="paper", color="tab:grey")
    best = max((number(rows[0], "equal_fps") or 0.0), (number(rows[0], "cost_fps") or 0.0))
    axes.axhline(best, color="tab:blue", label=f"ours, best ({best:.1f})")
    axes.set_ylabel("frames per second")
    axes.legend(fontsize=7)


def plot_balance(axes, rows):
    for partition, colour in (("equal", "tab:blue"), ("cost", "tab:orange")):
        part = [r for r in rows if r.get("partition") == partition]
        ranks = [r["ranks"] for r in part]
        axes.plot(ranks, [r["total_ms"] for r in part], "-o", color=colour,
                  label=f"{partition}: total (slowest rank)")
        axes.plot(ranks, [r["mean_ms"] for r in part], ":s", color=colour,
                  label=f"{partition}: mean rank")
    axes.set_xticks(sorted({r["ranks"] for r in rows}))
    axes.set_xlabel("ranks")
    axes.set_ylabel("compositing ms per frame")
    axes.legend(fontsize=7)


def plot_codecs(axes, rows):
    labels = [f"{r['codec']}\n{r['format']}" for r in rows]
    bottoms = [0.0] * len(rows)
    for key, name in (("encode_ms", "encode"), ("transfer_100m_ms", "transfer, 100 Mbit/s"),
                      ("decode_ms", "decode")):
        heights = [number(r, key) or 0.0 for r in rows]
        axes.bar(labels, heights, bottom=bottoms, label=name)
        bottoms = [b + h for b, h in zip(bottoms, heights)]
    axes.set_ylabel("ms per frame")
    axes.tick_params(axis="x", labelsize=6)
    axes.legend(fontsize=7)


def plot_sizes(axes, rows, columns):
    sizes = [int(str(r["size"]).split("x")[0]) for r in rows]
    for key in ("sw_cpu_frame_ms", "sw_gl_frame_ms", "single_process_ms", "reference_ms"):
        label = next((c["label"] for c in columns if c["key"] == key), key)
        points = [(s, number(r, key)) for s, r in zip(sizes, rows) if number(r, key)]
        if points:
            xs, ys = zip(*points)
            axes.plot(xs, ys, "-o", label=label)
    axes.set_yscale("log")
    axes.set_xticks(sizes)
    axes.set_xlabel("output size (pixels per side)")
    axes.set_ylabel("ms per frame (log)")
    axes.legend(fontsize=7)


def plot_rates(axes, rows, label_of):
    measured = [r for r in rows if number(r, "fps") is not None]
    axes.bar([label_of(r) for r in measured], [r["fps"] for r in measured], color="tab:blue")
    axes.set_ylabel("frames per second")
    axes.tick_params(axis="x", labelsize=7, rotation=30)


def draw(axes, data):
    figure, rows = data["figure"], data["rows"]
    if figure in ("6", "7", "8"):
        plot_stages(axes, rows)
    elif figure == "table1":
        plot_table1(axes, rows)
    elif figure == "9":
        plot_balance(axes, rows)
    elif figure == "10":
        plot_codecs(axes, rows)
    elif figure == "11":
        plot_sizes(axes, rows, data.get("columns", []))
    elif figure == "stereo":
        plot_rates(axes, rows, lambda r: r["config"])
    elif figure == "pipelining":
        plot_rates(axes, rows, lambda r: f"{r['pipeline']} in flight\nrun {r['run']}")
    else:
        fail(f"no chart for figure '{figure}'")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("json", help="a figure's JSON from sw-bench paper")
    parser.add_argument("png", help="where to write the chart")
    args = parser.parse_args()
    data = load(args.json)
    plt = plot_json.pyplot()
    if not data["rows"]:
        fail(f"{args.json}: no rows")
    fig, axes = plt.subplots(figsize=(7, 4))
    draw(axes, data)
    name = data["figure"]
    heading = f"Fig. {name}" if name.isdigit() else ("Table 1" if name == "table1" else name)
    axes.set_title(f"{heading}: {data['title']}", fontsize=9)
    axes.grid(True, axis="y", linewidth=0.3)
    fig.tight_layout()
    fig.savefig(args.png, dpi=100)
    print(f"plot_paper.py: {args.png}")


if __name__ == "__main__":
    main()
