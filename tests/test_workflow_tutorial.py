"""The tutorial (docs/examples/tutorial.py) runs from start to end, as a user would run it."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TUTORIAL = ROOT / "docs" / "examples" / "tutorial.py"


def test_tutorial_runs_and_draws_its_figures(tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg")
    proc = subprocess.run(
        [sys.executable, str(TUTORIAL)],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    work = tmp_path / "tutorial_run"
    for name in ("contact_force.png", "daf_vs_speed.png", "my_study.yaml"):
        assert (work / name).stat().st_size > 0, name
    results = work / "results" / "tutorial_wheelsets"
    assert len(list((results / "cases").rglob("*.nc"))) == 4  # 2 masses x 2 speeds
    assert "vehicle.wheelset_mass_kg" in proc.stdout
    assert "('case', 'wheel') kg" in proc.stdout
