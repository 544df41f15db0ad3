#!/usr/bin/env python3
"""Draws docs/images/pipeline.png, the data flow of docs/architecture.md: from the scene file
through the loader, the renderer and the frame scheduler to the integrator's two kinds of
generalized sample (blocks, beam samples) and the film, the only writer of frame files.

    /usr/bin/python3 scripts/pipeline_figure.py     (Debian's python3-matplotlib)"""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import FancyBboxPatch  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "docs", "images", "pipeline.png")

fig, ax = plt.subplots(figsize=(11, 7.2), dpi=110)
ax.set_xlim(0, 110)
ax.set_ylim(0, 72)
ax.axis("off")

CORE, PLUGIN, DATA = "#dbe8f6", "#fbe3c8", "#ffffff"


def box(x, y, w, h, title, lines=(), colour=CORE):
    ax.add_patch(FancyBboxPatch((x, y), w, h, boxstyle="round,pad=0.4", fc=colour, ec="#333333",
                                lw=1))
    ax.text(x + w / 2, y + h - 1.6, title, ha="center", va="top", fontsize=9.5,
            fontweight="bold")
    for k, line in enumerate(lines):
        ax.text(x + w / 2, y + h - 4.4 - 2.6 * k, line, ha="center", va="top", fontsize=8)
    return (x, y, w, h)


def arrow(x0, y0, x1, y1, label=None, side="right"):
    ax.annotate("", xy=(x1, y1), xytext=(x0, y0),
                arrowprops=dict(arrowstyle="-|>", color="#333333", lw=1.2))
    if label:
        dx = 0.8 if side == "right" else -0.8
        ax.text((x0 + x1) / 2 + dx, (y0 + y1) / 2, label, fontsize=7.5, style="italic",
                ha="left" if side == "right" else "right", va="center")


# Row 1: the scene language and the loader.
box(1, 60, 14, 9, "scene.pbrt", ["(Include, Import)"], DATA)
box(19, 60, 24, 9, "lexer, parser,", ["scene builder", "core/scene"])
box(47, 60, 20, 9, "SceneDescription", ["plain data with", "source locations"], DATA)
box(71, 60, 20, 9, "loader", ["checks, capabilities,", "core/plugin"])
box(95, 60, 14, 9, "plugins +", ["Scene", "(geometry)"], DATA)
arrow(15.8, 64.5, 18.6, 64.5)
arrow(43.8, 64.5, 46.6, 64.5)
arrow(67.8, 64.5, 70.6, 64.5)
arrow(91.8, 64.5, 94.6, 64.5)

# Row 2: renderer and scheduler.
box(71, 45, 38, 9, "Renderer (src/renderers)",
    ["which frames exist, where each camera stands", "still: one; sequence: placements, vertices"],
    PLUGIN)
box(17, 45, 46, 9, "frame scheduler (core/pipeline)",
    ["shard, --resume, parallel frames or ordered batches,",
     "progress, stops, per-frame timing, manifest"])
arrow(102, 59.4, 102, 54.6)
arrow(70.6, 49.5, 63.8, 49.5, "frames")

# Row 3: the integrator's unit of work.
box(1, 22, 108, 17, "SurfaceIntegrator::renderFrames (a frame, or a batch it asked for)", [],
    PLUGIN)
box(4, 24, 48, 10, "BlockIntegrator: answers rays",
    ["sampler -> SampleBlock -> camera -> RayBlock", "-> evaluate -> ValueBlock"], "#fff4e6")
box(58, 24, 48, 10, "whole-face integrators: GL, exact",
    ["render or beam-trace whole faces", "-> BeamSample (a face of visible fractions)"],
    "#fff4e6")
arrow(40, 44.4, 40, 39.6, "FrameScheduling: parallel frames, batch size", "right")

# Row 4: the film and the files.
box(17, 4, 76, 11, "Film: the only writer of frame files",
    ["accumulates blocks and beam samples per frame, writes binary or coverage vismaps",
     "or images, and judges for --resume which of its files are complete"], PLUGIN)
arrow(28, 23.4, 40, 15.6, "addBlock", "left")
arrow(82, 23.4, 70, 15.6, "addBeam, setIntegrals")
box(97, 4, 12, 11, "frame", ["files"], DATA)
arrow(93.8, 9.5, 96.6, 9.5)

ax.text(1, 0.6, "blue: core (no GL, no Embree)   orange: plugins (dynamically loaded)   "
        "white: data", fontsize=8, color="#444444")
fig.savefig(OUT, bbox_inches="tight")
print("wrote", OUT)
