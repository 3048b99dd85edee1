"""``Records``: the run records of a benchmark with its meta line and summaries."""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any


class Records(list[dict[str, Any]]):
    """Run records (dicts with the keys of ``indoorsim bench --json`` run lines), in run order.

    A plain ``list`` for every other purpose (``pandas.DataFrame(records)``,
    slicing, ``json.dumps``), plus ``meta``, the meta line of the benchmark
    that produced them (``None`` when unknown), and ``summaries``.
    ``save_jsonl`` writes them as the CLI does.
    """

    meta: dict[str, Any] | None

    def __init__(
        self,
        records: Iterable[dict[str, Any]] = (),
        meta: dict[str, Any] | None = None,
        summaries: list[dict[str, Any]] | None = None,
    ) -> None:
        super().__init__(records)
        self.meta = meta
        self._summaries = summaries

    @property
    def summaries(self) -> list[dict[str, Any]]:
        """Summaries per (scenario, planner): the stored ones, else ``summarize(self)``."""
        if self._summaries is not None:
            return self._summaries
        from indoorsim._indoorsim import summarize

        return summarize(self)
