"""Records as pandas tables: ``to_pandas`` and ``summary_frame`` (pandas is optional, imported lazily)."""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import pandas as pd

STATS = ("mean", "median", "std", "p90", "ci95")
"""The statistics of each metric in a summary, in column order."""


def _pandas() -> Any:
    try:
        import pandas
    except ImportError as err:
        raise ImportError(
            "indoorsim.to_pandas and indoorsim.summary_frame need pandas, which indoorsim does not "
            "install: pip install pandas"
        ) from err
    return pandas


def to_pandas(records: Iterable[dict[str, Any]]) -> pd.DataFrame:
    """Run records (``bench``, ``load_jsonl``, ``run(...).metrics``) as a DataFrame, one row per run.

    Columns are the record keys in record order (``scenario``, ``planner``,
    ``run_index``, ``seed``, ``status``, …); ``status`` and ``collision_with``
    are strings, missing values (``optimality_ratio`` without an optimum) NaN.
    """
    frame: pd.DataFrame = _pandas().DataFrame.from_records(list(records))
    return frame


def summary_frame(summaries: Iterable[dict[str, Any]]) -> pd.DataFrame:
    """Summaries (``summarize``, ``Records.summaries``) as a DataFrame, one row per (scenario, planner).

    Columns ``scenario``, ``planner``, ``runs``, ``success_rate``, then one
    column per metric and statistic, ``<metric>_<stat>`` (``plans_mean``,
    ``plans_ci95``, …; NaN where no run succeeded or a statistic is undefined).
    """
    pandas = _pandas()
    rows = []
    for summary in summaries:
        row: dict[str, Any] = {}
        for key, value in summary.items():
            if key == "type":
                continue
            if isinstance(value, dict) or (value is None and key not in {"scenario", "planner"}):
                stats = value or {}
                for stat in STATS:
                    row[f"{key}_{stat}"] = stats.get(stat)
            else:
                row[key] = value
        rows.append(row)
    frame: pd.DataFrame = pandas.DataFrame.from_records(rows)
    floats: pd.DataFrame = frame.astype({c: "float64" for c in frame.columns if str(c).endswith(STATS)})
    return floats
