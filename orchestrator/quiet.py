"""Keep native libraries' prints off standard output (PyBullet prints at connect), so that
`ismpc run --json` prints JSON only."""
from __future__ import annotations

import contextlib
import os
import sys


@contextlib.contextmanager
def native_stdout_to_stderr():
    """Send file descriptor 1 to stderr while the block runs (C-level writes included)."""
    try:
        sys.stdout.flush()
        saved = os.dup(1)
    except (OSError, ValueError):   # no real stdout (e.g. captured): nothing to protect
        yield
        return
    try:
        os.dup2(2, 1)
        yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)
