"""Printable calibration targets (chessboard and ChArUco) as PDF pages at exact physical size.

A PDF page has a size in inches; matplotlib writes a figure of ``figsize`` inches as a page of
exactly that size, and an axes that fills the whole figure with limits in millimetres maps
1 mm of data to 1 mm of paper. Every square is then drawn at its nominal size, independent of
the screen's or the printer driver's resolution, as long as the page is printed at 100 %
("actual size", not "fit to page"). Each page carries a 100 mm scale bar and the instructions
for checking the print with a ruler.

The board geometry returned with each page is what calibration needs: the inner corners in
millimetres on the board plane Z = 0, in the order OpenCV's detectors report them.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

MM_PER_INCH = 25.4
PAPER_MM = {"A4": (210.0, 297.0), "Letter": (215.9, 279.4)}   # (width, height), portrait
ARUCO_DICTIONARY = "DICT_4X4_50"


def _page(paper: str, landscape: bool):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    if paper not in PAPER_MM:
        raise ValueError(f"paper must be one of {sorted(PAPER_MM)}, got {paper!r}")
    w, h = PAPER_MM[paper]
    if landscape:
        w, h = h, w
    fig = Figure(figsize=(w / MM_PER_INCH, h / MM_PER_INCH))
    FigureCanvasAgg(fig)         # so that the page can also be drawn to pixels for a preview
    ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
    ax.set_xlim(0.0, w)
    ax.set_ylim(h, 0.0)          # y down, like an image: (x, y) in mm from the top-left corner
    ax.set_axis_off()
    return fig, ax, w, h


def _scale_bar_and_notes(ax, w, h, lines, y0):
    """A 100 mm bar with 10 mm ticks, and the ruler-check instructions below it."""
    from matplotlib.patches import Rectangle

    x0 = (w - 100.0) / 2
    for i in range(10):
        ax.add_patch(Rectangle((x0 + 10 * i, y0), 10.0, 3.0, facecolor="black" if i % 2 == 0 else "white",
                               edgecolor="black", linewidth=0.3))
    for i in range(11):
        ax.plot([x0 + 10 * i] * 2, [y0 + 3.0, y0 + 5.0], color="black", linewidth=0.3)
        ax.text(x0 + 10 * i, y0 + 8.0, f"{10 * i}", ha="center", va="center", fontsize=6)
    ax.text(x0 + 50, y0 - 3.0, "scale bar: 100 mm", ha="center", va="center", fontsize=7)
    for k, line in enumerate(lines):
        ax.text(12.0, y0 + 16.0 + 4.5 * k, line, ha="left", va="center", fontsize=7.5)


def _ruler_lines(what: str, square_mm: float, count: int, paper: str) -> list[str]:
    span = square_mm * count
    return [
        f"Print on {paper} at 100 % ('actual size'; never 'fit to page' or 'shrink to printable area').",
        f"Check with a ruler: the scale bar must measure 100.0 mm, and {count} squares of the {what} "
        f"{span:.1f} mm (one square {square_mm:g} mm).",
        "If they differ, measure the squares and use the measured size in the calibration (the focal length "
        "does not depend on it; the poses do).",
        "Glue the sheet flat on a rigid board (no waves, no bubbles): a bent target biases every parameter.",
    ]


def chessboard_geometry(inner=(9, 6), square_mm=20.0) -> np.ndarray:
    """Inner corners of a chessboard, (cols * rows, 3) in mm on Z = 0, row by row (OpenCV's order)."""
    cols, rows = inner
    y, x = np.mgrid[0:rows, 0:cols]
    return np.column_stack([x.ravel(), y.ravel(), np.zeros(x.size)]) * float(square_mm)


def chessboard_pdf(path, inner=(9, 6), square_mm=20.0, paper="A4", landscape=True) -> dict:
    """Write a chessboard with ``inner = (cols, rows)`` inner corners as a one-page PDF.

    The board has (cols + 1) x (rows + 1) squares of ``square_mm`` millimetres and a white margin
    of one square around it (the detectors need the quiet border). Raises ValueError when the
    board, its margin and the scale bar do not fit on the page.
    Returns {"path", "figure", "paper", "page_mm", "square_mm", "inner", "object_points"}.
    """
    from matplotlib.patches import Rectangle

    cols, rows = inner
    fig, ax, w, h = _page(paper, landscape)
    bw, bh = (cols + 1) * square_mm, (rows + 1) * square_mm
    if bw + square_mm > w - 10 or bh + square_mm + 48 > h:
        raise ValueError(f"a {cols + 1} x {rows + 1} board of {square_mm} mm squares does not fit on {paper}")
    x0, y0 = (w - bw) / 2, 10.0 + square_mm / 2
    for i in range(rows + 1):
        for j in range(cols + 1):
            if (i + j) % 2 == 0:
                ax.add_patch(Rectangle((x0 + j * square_mm, y0 + i * square_mm), square_mm, square_mm,
                                       facecolor="black", edgecolor="none"))
    _scale_bar_and_notes(ax, w, h, _ruler_lines("top row", square_mm, cols + 1, paper), y0 + bh + square_mm / 2 + 6)
    ax.text(w / 2, 6.0, f"camgeo chessboard, {cols} x {rows} inner corners, {square_mm:g} mm squares",
            ha="center", va="center", fontsize=8)
    path = Path(path)
    fig.savefig(path, format="pdf")
    return {"path": path, "figure": fig, "paper": paper, "page_mm": (w, h), "square_mm": float(square_mm),
            "inner": (cols, rows), "object_points": chessboard_geometry(inner, square_mm)}


def charuco_board(squares=(7, 5), square_mm=27.0, marker_mm=20.0):
    """The cv2.aruco.CharucoBoard of ``squares = (cols, rows)`` squares, lengths in mm."""
    import cv2

    dictionary = cv2.aruco.getPredefinedDictionary(getattr(cv2.aruco, ARUCO_DICTIONARY))
    return cv2.aruco.CharucoBoard(tuple(squares), float(square_mm), float(marker_mm), dictionary)


def charuco_image(squares=(7, 5), square_mm=27.0, marker_mm=20.0, px_per_mm=6) -> np.ndarray:
    """The board as a uint8 image, ``px_per_mm`` pixels per millimetre, no margin."""
    board = charuco_board(squares, square_mm, marker_mm)
    size = (int(round(squares[0] * square_mm * px_per_mm)), int(round(squares[1] * square_mm * px_per_mm)))
    return board.generateImage(size, marginSize=0, borderBits=1)


def charuco_pdf(path, squares=(7, 5), square_mm=27.0, marker_mm=20.0, paper="A4", landscape=True) -> dict:
    """Write a ChArUco board (OpenCV's DICT_4X4_50 markers) as a one-page PDF at exact size.

    The board image is placed with ``extent`` in millimetres, so each square prints at
    ``square_mm``. Raises ValueError when it does not fit on the page.
    Returns {"path", "figure", "paper", "page_mm", "square_mm", "marker_mm", "squares", "object_points"}
    with the (cols - 1) * (rows - 1) inner corners in mm (Z = 0) in the order of their ids.
    """
    cols, rows = squares
    fig, ax, w, h = _page(paper, landscape)
    bw, bh = cols * square_mm, rows * square_mm
    if bw + square_mm > w - 10 or bh + square_mm + 48 > h:
        raise ValueError(f"a {cols} x {rows} ChArUco board of {square_mm} mm squares does not fit on {paper}")
    x0, y0 = (w - bw) / 2, 12.0 + square_mm / 2
    ax.imshow(charuco_image(squares, square_mm, marker_mm), cmap="gray", vmin=0, vmax=255,
              extent=(x0, x0 + bw, y0 + bh, y0), interpolation="none")   # "none": embedded as is in the PDF
    ax.set_xlim(0.0, w)
    ax.set_ylim(h, 0.0)
    _scale_bar_and_notes(ax, w, h, _ruler_lines("top row", square_mm, cols, paper), y0 + bh + square_mm / 2 + 6)
    ax.text(w / 2, 6.0, f"camgeo ChArUco board, {cols} x {rows} squares of {square_mm:g} mm, markers {marker_mm:g} mm, "
            f"{ARUCO_DICTIONARY}", ha="center", va="center", fontsize=8)
    path = Path(path)
    fig.savefig(path, format="pdf")
    board = charuco_board(squares, square_mm, marker_mm)
    return {"path": path, "figure": fig, "paper": paper, "page_mm": (w, h), "square_mm": float(square_mm),
            "marker_mm": float(marker_mm), "squares": (cols, rows),
            "object_points": np.asarray(board.getChessboardCorners(), float)}


def pdf_page_size_mm(path) -> tuple[float, float]:
    """(width, height) in mm of the first page of a PDF, read from its MediaBox."""
    import re

    text = Path(path).read_bytes().decode("latin-1")
    m = re.search(r"/MediaBox\s*\[\s*([-\d.]+)\s+([-\d.]+)\s+([-\d.]+)\s+([-\d.]+)\s*\]", text)
    if not m:
        raise ValueError(f"{path}: no MediaBox found")
    x0, y0, x1, y1 = map(float, m.groups())
    return (x1 - x0) * MM_PER_INCH / 72.0, (y1 - y0) * MM_PER_INCH / 72.0
