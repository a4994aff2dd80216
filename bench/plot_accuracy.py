#!/usr/bin/env python3
"""Plots bench_accuracy's rows: GPU time (x) against the percentage of pixels whose visible
particle differs from the exact reference (y, log scale), one panel per scene, one marker per
renderer, each point labelled with its quality (exact, or fast's splat threshold in pixels). Rows that were unavailable are listed in their
panel instead of plotted. Pixels that match exactly (0 %) are drawn on the panel's floor line.

    python3 bench/plot_accuracy.py results.json docs/images/accuracy.png
"""
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")  # headless: no display on CI machines
import matplotlib.pyplot as plt  # noqa: E402

MARKERS = {"compute": ("o", "tab:blue"), "graphics": ("s", "tab:orange")}


def quality_label(row):
    return "exact" if row["quality"] == "exact" else f"{row['splat_below']:g} px"


def label_groups(rows):
    """Rows of one renderer whose error agrees to two digits (usually the same image: no sphere
    crossed the threshold in between) get one label, at the fastest point, instead of a pile."""
    groups = {}
    for r in rows:
        groups.setdefault(f"{r['id_mismatch_pct']:.1e}", []).append(r)
    for group in groups.values():
        fastest = min(group, key=lambda r: r["time_ms"])
        yield fastest, ", ".join(quality_label(r) for r in group)


def plot_scene(ax, scene, rows):
    measured = [r for r in rows if "unavailable" not in r and r.get("time_ms") is not None]
    nonzero = [r["id_mismatch_pct"] for r in measured if r["id_mismatch_pct"] > 0]
    floor = min(nonzero) / 10 if nonzero else 1e-4
    for renderer, (marker, colour) in MARKERS.items():
        mine = [r for r in measured if r["renderer"] == renderer]
        if not mine:
            continue
        xs = [r["time_ms"] for r in mine]
        ys = [max(r["id_mismatch_pct"], floor) for r in mine]
        ax.scatter(xs, ys, marker=marker, color=colour, label=renderer, zorder=3)
        below = renderer != "compute"  # compute labels above the points, graphics below
        for r, text in label_groups(mine):
            ax.annotate(text, (r["time_ms"], max(r["id_mismatch_pct"], floor)),
                        textcoords="offset points", xytext=(4, -10 if below else 4), fontsize=7,
                        color=colour)
    ax.axhline(floor, color="0.8", linestyle=":", zorder=1)
    ax.text(0.01, 0.02, "dotted: 0 % (identical visible particle)", transform=ax.transAxes,
            fontsize=6, color="0.5")
    missing = sorted({f"{r['renderer']}: {r['unavailable'][:60]}" for r in rows
                      if "unavailable" in r})
    if missing:
        ax.text(0.01, 0.95, "unavailable\n" + "\n".join(missing), transform=ax.transAxes,
                fontsize=6, color="tab:red", va="top")
    times = [r["time_ms"] for r in measured]
    if times and max(times) > 10 * min(times):
        ax.set_xscale("log")
    top = max([r["id_mismatch_pct"] for r in measured] + [floor])
    ax.set_ylim(floor / 3, top * 5)
    ax.set_yscale("log")
    ax.margins(x=0.25)  # room for the labels of the outermost points
    ax.set_title(scene, fontsize=9)
    ax.set_xlabel("GPU time, render + resolve (ms, median)", fontsize=8)
    ax.set_ylabel("pixels whose visible particle differs (%)", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.grid(True, which="major", alpha=0.3)
    ax.legend(fontsize=7, loc="upper right")


def main(argv):
    if len(argv) != 3:
        sys.exit(f"usage: {argv[0]} RESULTS.json OUT.png")
    with open(argv[1]) as f:
        rows = json.load(f)
    if not rows:
        sys.exit(f"{argv[1]}: no rows")
    scenes = list(dict.fromkeys(r["scene"] for r in rows))
    columns = 2 if len(scenes) > 1 else 1
    lines = math.ceil(len(scenes) / columns)
    fig, axes = plt.subplots(lines, columns, figsize=(6 * columns, 4.5 * lines), squeeze=False)
    for ax, scene in zip(axes.flat, scenes):
        plot_scene(ax, scene, [r for r in rows if r["scene"] == scene])
    for ax in list(axes.flat)[len(scenes):]:
        ax.axis("off")
    devices = ", ".join(sorted({r["device"] for r in rows}))
    fig.suptitle(f"vkinsitu: time against error of each renderer x quality, on {devices}",
                 fontsize=11)
    fig.tight_layout(rect=(0, 0, 1, 0.97))  # below the title
    fig.savefig(argv[2], dpi=110)


if __name__ == "__main__":
    main(sys.argv)
