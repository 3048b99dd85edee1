"""The stubs match the native module (mypy.stubtest) and type-check real use (mypy --strict)."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

pytest.importorskip("mypy", reason="mypy is a test dependency (pip install 'indoorsim[test]')")


def run_mypy_module(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", *args], cwd=cwd, capture_output=True, text=True, check=False, timeout=600
    )


@pytest.mark.slow
def test_stubtest_finds_no_mismatch(tmp_path: Path) -> None:
    result = run_mypy_module("mypy.stubtest", "indoorsim", cwd=tmp_path)
    assert result.returncode == 0, result.stdout + result.stderr


@pytest.mark.slow
def test_mypy_strict_accepts_typed_use(tmp_path: Path) -> None:
    snippet = tmp_path / "use_indoorsim.py"
    snippet.write_text(
        textwrap.dedent(
            """
            from typing import assert_type

            import numpy as np
            import numpy.typing as npt

            import indoorsim

            m = indoorsim.Map.from_numpy(np.zeros((3, 4), dtype=np.uint8), resolution=0.05)
            assert_type(m, indoorsim.Map)
            assert_type(m.cells, npt.NDArray[np.uint8])
            assert_type(m.blocked, npt.NDArray[np.bool_])
            assert_type(m.shape, tuple[int, int])
            assert_type(m.resolution, float | None)
            assert_type(m.origin, tuple[float, float, float] | None)
            assert_type(m.counts(), dict[str, int])
            assert_type(indoorsim.__version__, str)
            try:
                pass
            except indoorsim.PlanningError as err:
                assert_type(err, indoorsim.PlanningError)
            """
        )
    )
    bad = tmp_path / "misuse_indoorsim.py"
    bad.write_text("import indoorsim\nindoorsim.Map.from_numpy([[0]], resolution='x')\n")
    cache = str(tmp_path / "cache")
    ok = run_mypy_module("mypy", "--strict", "--cache-dir", cache, str(snippet), cwd=tmp_path)
    assert ok.returncode == 0, ok.stdout + ok.stderr
    wrong = run_mypy_module("mypy", "--strict", "--cache-dir", cache, str(bad), cwd=tmp_path)
    assert wrong.returncode == 1, wrong.stdout + wrong.stderr
    assert "resolution" in wrong.stdout
