"""Matplotlib set-up, shared figure furniture, and the writer that saves figures and the manifest.

Determinism: Matplotlib's built-in defaults are used (a user's matplotlibrc is ignored), SVG ids come from a
fixed hash salt, glyphs are embedded as paths and no date is written, so the same run gives the same bytes.
"""

import json
import os

import matplotlib

matplotlib.use("Agg")  # headless: never open a window
import matplotlib.pyplot as plt  # noqa: E402

# Metadata per format: no dates, so repeated runs give identical files.
_METADATA = {"png": {}, "svg": {"Date": None}, "pdf": {"CreationDate": None, "ModDate": None}}
FORMATS = tuple(_METADATA)

# Axis-label symbols per channel (mathtext).
SYM = {"theta": r"\theta", "q": "q"}
CHANNEL_NAME = {"theta": r"$\theta$ channel", "q": "$q$ channel"}


def configure():
    """Resets rcParams to Matplotlib's defaults plus the house style (call once, before any figure)."""
    matplotlib.rcdefaults()
    matplotlib.rcParams.update({
        "svg.hashsalt": "tentacle-plot",
        "svg.fonttype": "path",
        "savefig.dpi": 150,
        "font.size": 10,
        "axes.titlesize": 10,
        "legend.fontsize": 8,
        "axes.grid": True,
        "grid.alpha": 0.3,
        "path.simplify": True,
    })


def title(run, what):
    """Figure title: the scenario name, the figure's subject, and the run status when it is not ok."""
    text = f"{run.name}: {what}"
    if run.status != "ok":
        text += f"  [run {run.status}]"
    return text


def mark_phases(ax, run, names=False):
    """Shades every second phase and dots each phase start; with names, labels the phases above the axes."""
    if len(run.phases) < 2:
        return
    for k, ph in enumerate(run.phases):
        if k % 2 == 1:
            ax.axvspan(ph.t_start, ph.t_end, color="0.93", zorder=0, lw=0)
        if k > 0:
            ax.axvline(ph.t_start, color="0.35", ls=":", lw=0.9, zorder=1)
    if names:
        top = ax.secondary_xaxis("top")
        top.set_xticks([0.5 * (ph.t_start + ph.t_end) for ph in run.phases], [ph.label for ph in run.phases])
        top.tick_params(length=0, labelsize=8, labelcolor="0.25")


def _visible_axis_labels(ax):
    """{axis name: label} for every axis of ax that shows tick labels (those need a unit)."""
    axes = [("x", ax.xaxis), ("y", ax.yaxis)] + ([("z", ax.zaxis)] if hasattr(ax, "zaxis") else [])
    return {n: a.get_label_text() for n, a in axes
            if a.get_visible() and any(t.get_visible() and t.get_text() for t in a.get_ticklabels())}


class FigureWriter:
    """Saves each figure as NAME.FORMAT in the output directory and records it for manifest.json."""

    def __init__(self, outdir, formats):
        self.outdir = outdir
        self.formats = formats
        self.figures = []
        self.skipped = []

    def save(self, fig, name):
        files = []
        for fmt in self.formats:
            fname = f"{name}.{fmt}"
            fig.savefig(os.path.join(self.outdir, fname), format=fmt, metadata=_METADATA[fmt])
            files.append(fname)
        sup = fig._suptitle.get_text() if fig._suptitle is not None else ""
        self.figures.append({"name": name, "files": files, "title": sup,
                             "axes": [_visible_axis_labels(ax) for ax in fig.axes]})
        plt.close(fig)

    def skip(self, name, reason):
        self.skipped.append({"name": name, "reason": reason})

    def write_manifest(self, run):
        doc = {"scenario": run.name, "status": run.status, "figures": self.figures,
               "skipped": self.skipped, "warnings": run.warnings}
        with open(os.path.join(self.outdir, "manifest.json"), "w") as f:
            json.dump(doc, f, indent=1, sort_keys=True, ensure_ascii=False)
            f.write("\n")
