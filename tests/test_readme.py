"""The README's commands are the ones CI runs, and its examples run."""

import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]


def _bash_blocks(text: str) -> list[str]:
    return re.findall(r"```(?:bash|sh)\n(.*?)```", text, flags=re.S)


def test_ci_runs_the_readme_test_command():
    readme = (ROOT / "README.md").read_text()
    ci = (ROOT / ".ci" / "run").read_text()
    test_cmd = 'pip install ".[test]" && python -m pytest -n auto'
    assert any(test_cmd in block for block in _bash_blocks(readme)), "README lost its test command"
    assert test_cmd in ci, ".ci/run no longer runs the README's test command"


def test_quickstart_runs():
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "quickstart.py")],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "R(p q) == R(p) @ R(q):\nTrue" in r.stdout
