"""tools/examples/pressure_decay.py, the README's example, runs and writes its plot."""
import os
import subprocess
import sys

from conftest import SOURCE_DIR


def test_pressure_decay_example_writes_its_plot(tmp_path):
    out = tmp_path / "pressure.png"
    done = subprocess.run([sys.executable, str(SOURCE_DIR / "tools" / "examples" / "pressure_decay.py"), "-o", str(out)],
                          capture_output=True, text=True, timeout=300, env=dict(os.environ))
    assert done.returncode == 0, done.stderr
    assert out.stat().st_size > 10_000  # a real figure, not an empty file
    assert "1000 corrections replayed" in done.stdout
