"""examples/python/clear_pile.py, run as a user runs it."""
import os
import subprocess
import sys

from conftest import FIG1, ROOT


def test_clear_pile_prints_the_safe_step_of_fig1():
    out = subprocess.run([sys.executable, str(ROOT / "examples/python/clear_pile.py"), str(FIG1)],
                         check=True, capture_output=True, text=True, env=dict(os.environ)).stdout
    assert "7 objects, 8 support edges (eq):" in out  # plan_scene's strategy, as the CLI's
    assert "filters -> container  uncertain" in out
    safe = [line for line in out.splitlines() if "safe bimanual step" in line]
    assert len(safe) == 1
    assert "(lift filters container" in safe[0] and "secures container" in safe[0]


def test_clear_pile_reports_a_bad_scene(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"objects": 3}')
    r = subprocess.run([sys.executable, str(ROOT / "examples/python/clear_pile.py"), str(bad)],
                       capture_output=True, text=True, env=dict(os.environ))
    assert r.returncode == 2 and "bad.json" in r.stderr and "objects" in r.stderr
