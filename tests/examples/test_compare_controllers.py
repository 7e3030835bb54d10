"""examples/compare_controllers.py: one command writes the figure and the severity table."""

import importlib.util
from pathlib import Path

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "compare_controllers.py"


def test_compare_controllers_writes_figure_and_table(tmp_path, capsys):
    spec = importlib.util.spec_from_file_location("compare_controllers", EXAMPLE)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    assert mod.main(["--t-end", "30", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "compare_controllers.png").stat().st_size > 20_000
    lines = (tmp_path / "severity.csv").read_text().splitlines()
    assert lines[0].startswith("controller,kp,ki,stick_slip_severity,bit_stuck_fraction")
    assert [line.split(",")[0] for line in lines[1:]] == ["stiff PI", "SoftTorque", "ZTorque"]
    assert "| stiff PI |" in (tmp_path / "severity.md").read_text()
