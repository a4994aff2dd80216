#!/usr/bin/env python3
"""Plots where bench_render's frames spend their time: one horizontal bar per row, its GPU stages
stacked (occlusion culling's first marks, culling pass, survivor list's pass, screen binning,
deferred shading, the rest of the render, the resolve), one panel per device, with the memory
floor and 3x the floor of that device drawn as lines and each bar's ratio to the floor written
at its end. Each row is one bench_render JSON line; its `label` names the bar.

    python3 bench/plot_frame_stages.py rows.jsonl out.png --floor "NVIDIA H200=0.41" \
        --floor "NVIDIA H100 80GB HBM3=0.58"
"""
import argparse
import json
import sys

import matplotlib

matplotlib.use("Agg")  # headless: no display on CI machines
import matplotlib.pyplot as plt  # noqa: E402

# bench_render's median_ms keys, in the order a culled frame runs them; "rest" is what the render
# holds beyond them (clears, the dilation, the large pass), and the resolve follows the render.
STAGES = [
    ("occluders", "first marks", "tab:blue"),
    ("occlusion_cull", "culling pass", "tab:orange"),
    ("occlusion_survivors", "survivor list's pass", "tab:green"),
    ("binning", "screen binning", "tab:olive"),
    ("shading", "deferred shading", "tab:purple"),
    ("rest", "rest of the render", "tab:gray"),
    ("resolve", "resolve", "tab:brown"),
]


def stage_times(row):
    m = row["median_ms"]
    times = {key: m.get(key, 0.0) for key, _, _ in STAGES if key != "rest"}
    inside = sum(v for k, v in times.items() if k != "resolve")
    times["rest"] = max(m["render"] - inside, 0.0)
    return times


def parse_floors(pairs):
    floors = {}
    for pair in pairs:
        device, sep, ms = pair.rpartition("=")
        if not sep or not device:
            sys.exit(f"--floor: expected DEVICE=MS, got '{pair}'")
        try:
            floors[device] = float(ms)
        except ValueError:
            sys.exit(f"--floor: '{ms}' is not a number of milliseconds")
    return floors


def read_rows(path):
    rows = []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            if not line.strip():
                continue
            try:
                row = json.loads(line)
            except json.JSONDecodeError as e:
                sys.exit(f"{path}:{number}: not a JSON line ({e})")
            if "median_ms" not in row or "device" not in row:
                sys.exit(f"{path}:{number}: not a bench_render row (no median_ms or device)")
            rows.append(row)
    if not rows:
        sys.exit(f"{path}: no rows")
    return rows


def plot_device(ax, device, rows, floor):
    labels = [r.get("label", r.get("order", "")) for r in rows]
    y = list(range(len(rows)))[::-1]
    left = [0.0] * len(rows)
    for key, name, colour in STAGES:
        widths = [stage_times(r)[key] for r in rows]
        if not any(widths):  # a stage none of these frames ran (screen binning in culled ones)
            continue
        ax.barh(y, widths, left=left, color=colour, label=name, height=0.6)
        left = [a + b for a, b in zip(left, widths)]
    for yi, total in zip(y, left):
        text = f"{total:.2f} ms" + (f", {total / floor:.1f}x the floor" if floor else "")
        ax.text(total + 0.03, yi, text, va="center", fontsize=8)
    if floor:
        ax.axvline(floor, color="black", linestyle="--", linewidth=1)
        ax.axvline(3 * floor, color="tab:red", linestyle=":", linewidth=1.5)
        ax.text(floor, len(rows) - 0.4, " floor", fontsize=8)
        ax.text(3 * floor, len(rows) - 0.4, " 3x floor", fontsize=8, color="tab:red")
    ax.set_yticks(y)
    ax.set_yticklabels(labels, fontsize=8)
    ax.set_title(device, fontsize=10)
    ax.set_xlim(0, max(left) * 1.35)
    ax.set_ylim(-0.7, len(rows) - 0.1)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("rows", help="bench_render JSON lines, each with a 'label'")
    parser.add_argument("out", help="PNG to write")
    parser.add_argument("--floor", action="append", default=[], help="DEVICE=MS, repeatable")
    parser.add_argument("--title", default="Where a frame's time goes")
    args = parser.parse_args()
    floors = parse_floors(args.floor)
    rows = read_rows(args.rows)
    devices = list(dict.fromkeys(r["device"] for r in rows))
    heights = [len([r for r in rows if r["device"] == d]) for d in devices]
    size = (10, 1.0 + 0.55 * sum(heights) + 0.6 * len(devices))
    fig, axes = plt.subplots(len(devices), 1, figsize=size,
                             gridspec_kw={"height_ratios": heights}, squeeze=False)
    for ax, device in zip(axes[:, 0], devices):
        plot_device(ax, device, [r for r in rows if r["device"] == device], floors.get(device))
    axes[-1, 0].set_xlabel("GPU milliseconds (render stages, then the resolve)")
    legend = {}
    for ax in axes[:, 0]:
        for handle, name in zip(*ax.get_legend_handles_labels()):
            legend.setdefault(name, handle)
    order = [name for _, name, _ in STAGES if name in legend]
    handles, names = [legend[n] for n in order], order
    fig.legend(handles, names, loc="lower center", ncol=4, fontsize=8, frameon=False)
    fig.suptitle(args.title, fontsize=11)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    fig.savefig(args.out, dpi=110)


if __name__ == "__main__":
    main()
