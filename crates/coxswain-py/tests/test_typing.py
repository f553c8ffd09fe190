"""The stubs and py.typed are shipped: mypy checks the examples against the installed
package."""

from __future__ import annotations

import subprocess
import sys

import pytest

from conftest import REPO


def test_mypy_checks_the_examples(tmp_path) -> None:
    pytest.importorskip("mypy")
    done = subprocess.run(
        [sys.executable, "-m", "mypy", "--ignore-missing-imports", "--cache-dir", str(tmp_path),
         str(REPO / "examples" / "python")],
        capture_output=True, text=True,
    )
    assert done.returncode == 0, done.stdout + done.stderr
