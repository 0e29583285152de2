"""The error every trackprep call raises on bad input."""

from __future__ import annotations

from typing import Optional


class TrackError(ValueError):
    """A track input or an argument that trackprep cannot use.

    The message is the one the command line prints, e.g.
    ``track.csv:4:2: curvature: expected a number, found `x```.

    Attributes:
        file: the file (or DataFrame label) the problem is in, or None.
        line: its 1-based line (for a DataFrame: row index + 2), or None.
        column: its 1-based column (a field index for CSV), or None.
    """

    def __init__(
        self,
        message: str,
        file: Optional[str] = None,
        line: Optional[int] = None,
        column: Optional[int] = None,
    ) -> None:
        super().__init__(message)
        self.file = file
        self.line = line
        self.column = column
