"""``compare`` against scipy.stats and statsmodels on generated pair sets (SPEC §13 "Paired comparisons").

Each pair set goes through the public API: synthetic run records of two planners whose
``distance_ratio`` (or status) carries the generated values, paired by run_index.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from scipy import stats  # type: ignore[import-untyped]
from statsmodels.stats.multitest import multipletests  # type: ignore[import-untyped]

import indoorsim

FIELDS = [
    "scenario",
    "metric",
    "test",
    "baseline",
    "planner",
    "n",
    "positive",
    "negative",
    "zeros",
    "baseline_value",
    "planner_value",
    "difference",
    "ci95",
    "effect_size",
    "statistic",
    "method",
    "p_value",
    "p_holm",
    "significant",
]


@pytest.fixture(scope="module")
def template() -> dict[str, Any]:
    """A real run record, so the synthetic ones have every field."""
    return indoorsim.bench("B", "rrt", runs=1)[0]


def records_of(
    template: dict[str, Any],
    baseline: list[float] | list[bool],
    other: list[float] | list[bool],
    planner: str = "other",
    scenario: str = "S",
) -> list[dict[str, Any]]:
    """Runs of ``base`` and ``planner`` with ``distance_ratio`` values, or success flags."""
    out = []
    for name, values in (("base", baseline), (planner, other)):
        for i, value in enumerate(values):
            record = dict(template, scenario=scenario, planner=name, run_index=i, seed=1000 + i)
            if isinstance(value, bool):
                record["status"] = "reached" if value else "planner_failed"
            else:
                record["status"] = "reached"
                record["distance_ratio"] = float(value)
            out.append(record)
    return out


def pair_sets() -> list[tuple[str, np.ndarray, np.ndarray]]:
    """(label, baseline, planner) value sets: distinct values, ties, zeros, n = 5 … 200."""
    rng = np.random.default_rng(17)
    sets: list[tuple[str, np.ndarray, np.ndarray]] = []
    for n in (5, 8, 12, 20, 33, 50, 51, 80, 200):
        x = rng.normal(10.0, 2.0, n)
        sets.append((f"distinct n={n}", x, x + rng.normal(0.4, 1.0, n)))
    for n in (5, 7, 10, 13, 14, 25, 60, 120, 200):
        sets.append((f"ties and zeros n={n}", rng.integers(0, 5, n) * 0.5, rng.integers(0, 6, n) * 0.5))
    x = rng.normal(0.0, 1.0, 9)
    y = x + np.arange(1, 10) * 0.37
    y[4] = x[4]
    sets.append(("one zero n=9", x, y))
    sets.append(
        ("ties, no zeros n=10", np.zeros(10), np.array([1, 1, 2, 2, 2, -3, 4, 4, -5, 6], dtype=float))
    )
    sets.append(("ties, no zeros n=40", np.zeros(40), rng.integers(1, 4, 40) * rng.choice([-1.0, 1.0], 40)))
    sets.append(("all positive n=5", np.zeros(5), np.arange(1.0, 6.0)))
    sets.append(("large shift n=45", np.zeros(45), rng.normal(3.0, 1.0, 45)))
    return sets


def expected_method(d: np.ndarray) -> str:
    """scipy 1.17's ``method="auto"`` branch for the differences ``d``."""
    nonzero = np.abs(d[d != 0])
    has_ties = len(np.unique(nonzero)) < len(nonzero)
    if len(d) > 50:
        return "normal"
    if not has_ties and len(nonzero) == len(d):
        return "exact"
    return "permutation" if len(d) <= 13 else "normal"


@pytest.mark.parametrize(("label", "baseline", "planner"), pair_sets(), ids=[s[0] for s in pair_sets()])
def test_wilcoxon_matches_scipy(
    template: dict[str, Any], label: str, baseline: np.ndarray, planner: np.ndarray
) -> None:
    records = records_of(template, list(baseline), list(planner))
    (result,) = indoorsim.compare(records, metrics=["distance_ratio"])
    d = planner - baseline
    reference = stats.wilcoxon(planner, baseline)
    method = expected_method(d)
    assert result["method"] == method, label
    rel = 1e-9 if method in ("exact", "permutation") else 1e-6
    assert result["p_value"] == pytest.approx(float(reference.pvalue), rel=rel, abs=0.0), label
    assert result["statistic"] == pytest.approx(float(reference.statistic), rel=1e-12)
    nonzero = d[d != 0]
    ranks = stats.rankdata(np.abs(nonzero))
    r_plus, r_minus = ranks[nonzero > 0].sum(), ranks[nonzero < 0].sum()
    assert result["effect_size"] == pytest.approx((r_plus - r_minus) / (r_plus + r_minus), rel=1e-12)
    assert (result["n"], result["positive"], result["negative"], result["zeros"]) == (
        len(d),
        int((d > 0).sum()),
        int((d < 0).sum()),
        int((d == 0).sum()),
    )
    assert result["difference"] == pytest.approx(float(np.median(d)), rel=1e-12, abs=1e-15)
    assert result["baseline_value"] == pytest.approx(float(np.median(baseline)), rel=1e-12, abs=1e-15)
    low, high = result["ci95"]
    assert low <= result["difference"] <= high


def test_bootstrap_interval_agrees_with_plain_resampling(template: dict[str, Any]) -> None:
    rng = np.random.default_rng(5)
    baseline = rng.normal(5.0, 1.0, 61)
    planner = baseline + rng.normal(0.5, 1.0, 61)
    (result,) = indoorsim.compare(
        records_of(template, list(baseline), list(planner)), metrics=["distance_ratio"]
    )
    d = planner - baseline
    medians = np.median(rng.choice(d, size=(10_000, len(d)), replace=True), axis=1)
    naive = np.percentile(medians, [2.5, 97.5])
    width = naive[1] - naive[0]
    for ours, plain in zip(result["ci95"], naive, strict=True):
        assert abs(ours - plain) < 0.15 * width, (result["ci95"], naive)
    again = indoorsim.compare(records_of(template, list(baseline), list(planner)), metrics=["distance_ratio"])
    assert again[0]["ci95"] == result["ci95"], "seeded"
    other_seed = indoorsim.compare(
        records_of(template, list(baseline), list(planner)), metrics=["distance_ratio"], seed=1
    )
    assert other_seed[0]["ci95"] != result["ci95"]
    assert other_seed[0]["p_value"] == result["p_value"]


@pytest.mark.parametrize(
    ("baseline_only", "planner_only", "both", "neither"),
    [
        (0, 0, 10, 0),
        (0, 5, 3, 2),
        (1, 4, 0, 0),
        (7, 7, 1, 1),
        (3, 12, 50, 5),
        (40, 60, 90, 10),
        (2, 31, 0, 0),
    ],
)
def test_mcnemar_matches_binomtest(
    template: dict[str, Any], baseline_only: int, planner_only: int, both: int, neither: int
) -> None:
    baseline = [True] * baseline_only + [False] * planner_only + [True] * both + [False] * neither
    planner = [False] * baseline_only + [True] * planner_only + [True] * both + [False] * neither
    (result,) = indoorsim.compare(records_of(template, baseline, planner), metrics=["success"])
    discordant = baseline_only + planner_only
    expected = 1.0 if discordant == 0 else stats.binomtest(baseline_only, discordant, 0.5).pvalue
    assert result["p_value"] == pytest.approx(expected, rel=1e-9, abs=0.0)
    assert (result["test"], result["method"]) == ("mcnemar", "binomial")
    assert (result["positive"], result["negative"], result["n"]) == (
        planner_only,
        baseline_only,
        len(baseline),
    )
    if discordant:
        assert result["effect_size"] == pytest.approx((planner_only - baseline_only) / discordant)
    else:
        assert result["effect_size"] is None
    assert result["difference"] == pytest.approx((planner_only - baseline_only) / len(baseline))


def test_holm_matches_statsmodels_over_the_whole_call(template: dict[str, Any]) -> None:
    rng = np.random.default_rng(8)
    records: list[dict[str, Any]] = []
    for scenario in ("S1", "S2"):
        base = rng.normal(2.0, 0.5, 30)
        records += records_of(template, list(base), list(base), planner="base", scenario=scenario)[:30]
        for k, shift in enumerate((0.0, 0.05, 0.2, 0.6)):
            values = base + rng.normal(shift, 0.5, 30)
            records += records_of(template, list(base), list(values), planner=f"p{k}", scenario=scenario)[30:]
    results = indoorsim.compare(records, metrics=["distance_ratio", "success", "plans"])
    assert len(results) == 2 * 4 * 3
    p = [r["p_value"] for r in results]
    reject, adjusted, _, _ = multipletests(p, method="holm")
    assert [r["p_holm"] for r in results] == pytest.approx(list(adjusted), rel=1e-12, abs=0.0)
    assert [r["significant"] for r in results] == list(reject)
    assert {r["baseline"] for r in results} == {"base"}


def test_compare_bench_records_have_the_json_fields() -> None:
    records = indoorsim.bench("B", ["rrt", "rrt-connect"], runs=4, seed=3)
    results = indoorsim.compare(records)
    assert [r["metric"] for r in results] == [
        "success",
        "plans",
        "control_points",
        "distance_ratio",
        "planning_time_s",
    ]
    for result in results:
        assert list(result) == FIELDS
        assert (result["baseline"], result["planner"], result["n"]) == ("rrt", "rrt-connect", 4)
        assert 0.0 <= result["p_value"] <= result["p_holm"] <= 1.0
    flipped = indoorsim.compare(records, baseline="rrt-connect", metrics=["distance_ratio"])
    assert (flipped[0]["baseline"], flipped[0]["planner"]) == ("rrt-connect", "rrt")
    assert flipped[0]["difference"] == pytest.approx(-results[3]["difference"])


def test_compare_bad_input_is_value_error(template: dict[str, Any]) -> None:
    records = records_of(template, [1.0, 2.0], [2.0, 3.0])
    with pytest.raises(ValueError, match=r'metrics\[1\]: unknown metric "seed"'):
        indoorsim.compare(records, metrics=["plans", "seed"])
    with pytest.raises(ValueError, match="choices: success, plans"):
        indoorsim.compare(records, metrics=["bogus"])
    with pytest.raises(ValueError, match='baseline "nobody"'):
        indoorsim.compare(records, baseline="nobody")
    with pytest.raises(ValueError, match="only one planner"):
        indoorsim.compare(records[:2])
    with pytest.raises(ValueError, match=r"records\[0\]"):
        indoorsim.compare([{"scenario": "S"}])
    with pytest.raises(ValueError, match="no run records"):
        indoorsim.compare([])
    with pytest.raises(ValueError, match="no metric"):
        indoorsim.compare(records, metrics=[])
    with pytest.raises(TypeError):
        indoorsim.compare(records, metrics="plans")
