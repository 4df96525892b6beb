"""The README's Python example runs verbatim from the repository root."""
import os
import re
import subprocess
import sys

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def test_the_readme_example_runs_verbatim():
    with open(os.path.join(SOURCE, "README.md"), encoding="utf-8") as f:
        readme = f.read()
    m = re.search(r"<!-- python-example -->\n```python\n(.*?)```", readme, re.S)
    assert m, "README.md has no <!-- python-example --> block"
    out = subprocess.run([sys.executable, "-c", m.group(1)], cwd=SOURCE, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    assert "ISO/TS 18571" in out.stdout
    assert "missing: ['achilles_hysteresis']" in out.stdout
