"""A small single-stroke font for engraving: every glyph is a few polylines, no outlines, no font files.

Glyphs are drawn on a grid 4 units wide and 6 tall (the cap height), with the
baseline at 0; each advances 5 units. Lower-case letters are engraved as
capitals; a character the table lacks is engraved as ``?``.
"""

from __future__ import annotations

import numpy as np

__all__ = ["CAP_HEIGHT", "ADVANCE", "GLYPHS", "glyph_strokes", "text_strokes", "text_width"]

#: Height of a capital in grid units.
CAP_HEIGHT = 6.0
#: Distance from one glyph's origin to the next, in grid units.
ADVANCE = 5.0

# Each glyph: polylines separated by ";", points "x,y" separated by spaces.
_TABLE = {
    "A": "0,0 0,4 2,6 4,4 4,0; 0,3 4,3",
    "B": "0,0 0,6 3,6 4,5 4,4 3,3 0,3; 3,3 4,2 4,1 3,0 0,0",
    "C": "4,5 3,6 1,6 0,5 0,1 1,0 3,0 4,1",
    "D": "0,0 0,6 2,6 4,4 4,2 2,0 0,0",
    "E": "4,6 0,6 0,0 4,0; 0,3 3,3",
    "F": "4,6 0,6 0,0; 0,3 3,3",
    "G": "4,5 3,6 1,6 0,5 0,1 1,0 3,0 4,1 4,3 2,3",
    "H": "0,0 0,6; 4,0 4,6; 0,3 4,3",
    "I": "1,6 3,6; 2,6 2,0; 1,0 3,0",
    "J": "4,6 4,1 3,0 1,0 0,1",
    "K": "0,0 0,6; 4,6 0,2; 1,3 4,0",
    "L": "0,6 0,0 4,0",
    "M": "0,0 0,6 2,3 4,6 4,0",
    "N": "0,0 0,6 4,0 4,6",
    "O": "1,0 0,1 0,5 1,6 3,6 4,5 4,1 3,0 1,0",
    "P": "0,0 0,6 3,6 4,5 4,4 3,3 0,3",
    "Q": "1,0 0,1 0,5 1,6 3,6 4,5 4,1 3,0 1,0; 2,2 4,0",
    "R": "0,0 0,6 3,6 4,5 4,4 3,3 0,3; 2,3 4,0",
    "S": "4,5 3,6 1,6 0,5 0,4 1,3 3,3 4,2 4,1 3,0 1,0 0,1",
    "T": "0,6 4,6; 2,6 2,0",
    "U": "0,6 0,1 1,0 3,0 4,1 4,6",
    "V": "0,6 2,0 4,6",
    "W": "0,6 1,0 2,4 3,0 4,6",
    "X": "0,0 4,6; 0,6 4,0",
    "Y": "0,6 2,3 4,6; 2,3 2,0",
    "Z": "0,6 4,6 0,0 4,0",
    "0": "1,0 0,1 0,5 1,6 3,6 4,5 4,1 3,0 1,0; 0,1 4,5",
    "1": "1,5 2,6 2,0; 1,0 3,0",
    "2": "0,5 1,6 3,6 4,5 4,4 0,0 4,0",
    "3": "0,5 1,6 3,6 4,5 4,4 3,3 1,3; 3,3 4,2 4,1 3,0 1,0 0,1",
    "4": "3,0 3,6 0,2 4,2",
    "5": "4,6 0,6 0,3 3,3 4,2 4,1 3,0 0,0",
    "6": "4,5 3,6 1,6 0,5 0,1 1,0 3,0 4,1 4,2 3,3 0,3",
    "7": "0,6 4,6 1,0",
    "8": "1,3 0,4 0,5 1,6 3,6 4,5 4,4 3,3 1,3 0,2 0,1 1,0 3,0 4,1 4,2 3,3",
    "9": "4,3 1,3 0,4 0,5 1,6 3,6 4,5 4,1 3,0 1,0",
    "-": "1,3 3,3",
    "_": "0,0 4,0",
    "+": "1,3 3,3; 2,2 2,4",
    "/": "0,0 4,6",
    "\\": "0,6 4,0",
    ":": "2,1 2,1.5; 2,4 2,4.5",
    ".": "2,0 2,0.5",
    ",": "2,0.5 1.5,-1",
    "(": "3,6 2,5 2,1 3,0",
    ")": "1,6 2,5 2,1 1,0",
    "#": "1,0 1.5,6; 2.5,0 3,6; 0,2 4,2; 0,4 4,4",
    "=": "0,2 4,2; 0,4 4,4",
    "'": "2,6 2,4.5",
    "?": "0,5 1,6 3,6 4,5 4,4 2,3 2,2; 2,0 2,0.5",
    " ": "",
}


def _parse(text: str) -> tuple[np.ndarray, ...]:
    strokes = []
    for line in filter(None, (part.strip() for part in text.split(";"))):
        strokes.append(np.array([[float(v) for v in point.split(",")] for point in line.split()]))
    return tuple(strokes)


#: Glyph polylines in grid units, shape (k, 2) each, keyed by character.
GLYPHS: dict[str, tuple[np.ndarray, ...]] = {char: _parse(strokes) for char, strokes in _TABLE.items()}


def glyph_strokes(char: str) -> tuple[np.ndarray, ...]:
    """The polylines of one character (grid units)."""
    if char in GLYPHS:
        return GLYPHS[char]
    upper = char.upper()
    return GLYPHS.get(upper, GLYPHS["?"])


def text_width(text: str, height: float) -> float:
    """Width of ``text`` engraved with capitals ``height`` mm tall (no spacing after the last glyph)."""
    if not text:
        return 0.0
    return (ADVANCE * (len(text) - 1) + 4.0) * height / CAP_HEIGHT


def text_strokes(text: str, height: float) -> list[np.ndarray]:
    """Polylines (mm, shape (k, 2) each) of ``text`` with its baseline on y = 0 from x = 0.

    A one-point stroke (a dot) is drawn as a very short line.
    """
    scale = height / CAP_HEIGHT
    strokes = []
    for index, char in enumerate(text):
        for stroke in glyph_strokes(char):
            points = (stroke + np.array([ADVANCE * index, 0.0])) * scale
            strokes.append(points)
    return strokes
