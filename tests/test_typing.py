"""The Python package type-checks cleanly with mypy (including the stubs of
the Rust extension, ``python/phfast/_core.pyi``). Skipped without mypy."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("mypy", reason="mypy is not installed")

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "python" / "phfast"


def test_mypy_clean(request: pytest.FixtureRequest, tmp_path: Path) -> None:
    if not PACKAGE.is_dir():
        pytest.skip(f"package sources not found at {PACKAGE}")
    # A persistent cache (pytest's, git-ignored) keeps re-runs well under a
    # second; a cold run takes a few seconds.
    cache = getattr(request.config, "cache", None)
    cache_dir = cache.mkdir("mypy") if cache is not None else tmp_path / "mypy_cache"
    proc = subprocess.run(
        [sys.executable, "-m", "mypy", "--cache-dir", str(cache_dir), "python/phfast/"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, f"mypy reported errors:\n{proc.stdout}{proc.stderr}"
