"""examples/cosim/ztorque_off_bottom.toml: the FMU-FMU system of the README runs from the command line, and
ZTorque keeps the bit turning on the off-bottom side-friction case."""
import csv
import subprocess
import sys
from pathlib import Path

import numpy as np

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "cosim" / "ztorque_off_bottom.toml"


def test_cli_runs_the_example_system_and_ztorque_never_sticks(tmp_path):
    out = tmp_path / "ztorque.csv"
    subprocess.run([sys.executable, "-m", "drillstring", "cosim", str(EXAMPLE), "--output", str(out), "--quiet"],
                   check=True, capture_output=True, text=True, timeout=300)
    with out.open() as f:
        rows = list(csv.DictReader(f))
    t = np.array([float(r["time"]) for r in rows])
    bit = np.array([float(r["string.bit.speed"]) for r in rows])
    assert t[-1] == 240.0
    late = bit[t > 160.0]
    assert np.all(late > 0.0)
    assert abs(late.mean() - 40.0 * 2 * np.pi / 60) < 0.05 * 40.0 * 2 * np.pi / 60
