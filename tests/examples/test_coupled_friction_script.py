"""examples/coupled_friction.py --quick: both figures, the drag/torque law to round-off, running in ends stick-slip."""

import importlib.util
from pathlib import Path

import numpy as np

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "coupled_friction.py"


def load_example():
    spec = importlib.util.spec_from_file_location("coupled_friction", EXAMPLE)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_coupled_friction_example_quick(tmp_path, capsys):
    mod = load_example()
    out = mod.run(tmp_path, quick=True)
    printed = capsys.readouterr().out

    for name in ("coupled_friction_drag_torque.png", "coupled_friction_stick_slip.png"):
        path = tmp_path / name
        assert path in out["figures"]
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert path.stat().st_size > 30_000

    # Figure 1: the simulated steady drag and torque follow F_d·v/|u| and C_d·r|Ω|/|u|.
    assert out["max_relative_difference"] < 1e-4
    assert f"{out['max_relative_difference']:.2e}" in printed
    sweep = out["sweep"]
    r, drag_d, torque_d = sweep["r"], sweep["drag_d"], sweep["torque_d"]
    for v in mod.RUN_IN_SPEEDS:
        drag, torque = sweep["drag"][1][v], sweep["torque"][1][v]
        assert np.all(np.diff(drag) < 0.0) and np.all(np.diff(torque) > 0.0)  # rotation cuts the drag
        a_drag, a_torque = mod.analytic_drag_torque(r, drag_d, v, sweep["omega"])
        np.testing.assert_allclose(drag, a_drag, rtol=1e-4)
        np.testing.assert_allclose(torque, a_torque, rtol=1e-4, atol=1e-4 * torque_d)
        # coupling 0: full dynamic drag, full torque once rotating
        np.testing.assert_allclose(sweep["drag"][0][v], drag_d, rtol=1e-4)
        np.testing.assert_allclose(sweep["torque"][0][v][sweep["omega"] > 0], torque_d, rtol=1e-3)

    # Figure 2: running in at 0.05 m/s removes the stick-slip with coupling 1, not with coupling 0.
    rows = {(row["coupling"], row["hoist_velocity"]): row for row in out["stick_slip"]}
    still, running_in = rows[(1, 0.0)], rows[(1, 0.05)]
    assert still["bit_stuck_fraction"] > 0.2
    assert running_in["bit_stuck_fraction"] < still["bit_stuck_fraction"]
    assert running_in["stick_slip_severity"] < 0.5 * still["stick_slip_severity"]
    assert rows[(0, 0.05)]["bit_stuck_fraction"] == still["bit_stuck_fraction"]
    assert "stuck [%]" in printed and "severity" in printed
