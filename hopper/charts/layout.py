"""Fixed margins for a chart with one axes: the figure is drawn once when it is saved.

matplotlib's constrained layout measures every label before each save and so draws the figure twice (a measuring
pass and the real one); fixed margins, in inches, that hold the labels of these charts (tick labels of up to four
characters, one axis label per side, a one-line title) draw it once. tests/charts/test_layout.py checks that every
label of the report's charts lies inside its figure and clear of the others.
"""
from __future__ import annotations

from matplotlib.axes import Axes
from matplotlib.figure import Figure

#: margins around the axes (inches): the y tick labels and label, the last x tick label's half, the x tick labels and
#: label, the title
LEFT, RIGHT, BOTTOM, TOP = 0.72, 0.28, 0.56, 0.38
#: a legend under the axes (`legend_below`): the height of its first row and of each further one (inches; x-small
#: text, matplotlib's default paddings)
LEGEND_ROW, LEGEND_NEXT_ROW = 0.32, 0.16


def single_axes(width: float, height: float) -> tuple[Figure, Axes]:
    """A figure of width × height inches with one axes inside the fixed margins."""
    figure = Figure(figsize=(width, height))
    figure.subplots_adjust(left=LEFT / width, right=1.0 - RIGHT / width, bottom=BOTTOM / height,
                           top=1.0 - TOP / height)
    return figure, figure.add_subplot()


def legend_below(figure: Figure, ncol: int = 3) -> None:
    """Move the legend of the figure's axes under its x label, raising the axes' bottom by the legend's rows."""
    ax = figure.axes[0]
    if ax.get_legend() is not None:
        ax.get_legend().remove()
    handles, labels = ax.get_legend_handles_labels()
    if not labels:
        return
    rows = -(-len(labels) // ncol)
    raise_by = (LEGEND_ROW + (rows - 1) * LEGEND_NEXT_ROW) / figure.get_figheight()
    figure.subplots_adjust(bottom=figure.subplotpars.bottom + raise_by)
    figure.legend(handles, labels, loc="lower center", ncol=ncol, fontsize="x-small")
