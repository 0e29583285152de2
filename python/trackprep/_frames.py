"""DataFrames in and out of the compiled module, shared by build and lv."""

from __future__ import annotations

from typing import Any, Iterable, Optional, Tuple

import numpy as np
import pandas as pd


def table_csv(frame: Any) -> Optional[str]:
    """A pandas or polars DataFrame as CSV text (None for anything else).

    Both writers give shortest round-trip digits, so no value changes."""
    if isinstance(frame, pd.DataFrame):
        return frame.to_csv(index=False)
    if type(frame).__module__.split(".")[0] == "polars" and hasattr(frame, "write_csv"):
        return frame.write_csv()
    return None


def pandas_frame(columns: Iterable[Tuple[str, Any]]) -> pd.DataFrame:
    """A pandas DataFrame of (name, values) pairs: arrays as they are, lists
    of words (None where empty) as object columns."""
    return pd.DataFrame(
        {name: values if isinstance(values, np.ndarray) else pd.Series(values, dtype=object) for name, values in columns}
    )
