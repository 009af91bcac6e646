"""`ancfgen run scene | head`: a closed stdout stops the log, not the run (its results are written, the exit
status is the run's, no traceback)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_a_closed_pipe_on_stdout_loses_nothing(tmp_path):
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "ancfgen.cli", "run", str(ROOT / "scenes" / "cantilever.toml"),
                             "--out", str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=ROOT)
    assert proc.stdout is not None and proc.stderr is not None
    proc.stdout.close()  # the reader is gone before the first line: every print meets EPIPE
    stderr = proc.stderr.read().decode()
    assert proc.wait(timeout=300) == 0, stderr
    assert "Traceback" not in stderr and "BrokenPipe" not in stderr, stderr
    record = json.loads((out / "results.json").read_text())
    assert record["status"] == "converged" and (out / "shape.png").exists()
