"""Natural frequencies of the simulated string against exact answers."""
import numpy as np
import pytest

from drillstring import _core
from tests.helpers.physics import clamped_bit_inertia_roots, polar_moment, spectral_peaks


def free_vibration(params, seconds):
    """Bit speed of a free vibration started by a short speed impulse in the middle of the string."""
    core = _core.Core(params)
    state = core.get_state()
    down = np.zeros(len(state.down))
    down[2 * (len(down) // 6)] = 1000.0  # an even segment: the lattice carries α there at step 0
    core.set_state(state.with_waves(down=down))
    res = core.run(seconds, core.dt)
    return res["bit.speed"], core.dt


def test_clamped_top_with_bit_inertia_matches_kl_tan_kl():
    # One section, top held still, lumped bit inertia: kL·tan(kL) = ρJL/I_B (Saldivar–Mondié numbers).
    length, od, id_, rho, g, ib = 1172.0, 0.127, 0.10861, 7983.0, 79.3e9, 89.0
    params = {"topdrive.mode": 1, "pipe.length": length, "bha.length": 0.0, "pipe.outer_diameter": od,
              "pipe.inner_diameter": id_, "material.density": rho, "material.shear_modulus": g,
              "bit.inertia": ib, "solver.cell_length": 5.0}
    c = np.sqrt(g / rho)
    kl = clamped_bit_inertia_roots(rho * polar_moment(od, id_) * length / ib, 4)
    expected_hz = kl * c / length / (2 * np.pi)
    speed, dt = free_vibration(params, 400.0)
    measured = spectral_peaks(speed, dt, expected_hz)
    np.testing.assert_allclose(measured, expected_hz, rtol=5e-3)


def test_multi_section_string_matches_transfer_matrices():
    # Pipe, heavy-weight pipe and collars with a top-drive inertia and a bit inertia.
    sections = [
        {"name": "pipe", "length": 1800.0, "outer_diameter": 0.127, "inner_diameter": 0.10861},
        {"name": "hwdp", "length": 250.0, "outer_diameter": 0.127, "inner_diameter": 0.0762},
        {"name": "collars", "length": 150.0, "outer_diameter": 0.1715, "inner_diameter": 0.0714},
    ]
    params = {"topdrive.mode": 0, "topdrive.inertia": 900.0, "bit.inertia": 40.0, "solver.cell_length": 5.0}
    exact_hz = _core.natural_frequencies(sections, "inertia", 900.0, 40.0, 4) / (2 * np.pi)
    core = _core.Core(params, sections=sections)
    state = core.get_state()
    down = np.zeros(len(state.down))
    down[2 * (len(down) // 6)] = 1000.0  # an even segment: the lattice carries α there at step 0
    core.set_state(state.with_waves(down=down))
    res = core.run(400.0, core.dt)
    measured = spectral_peaks(res["bit.speed"], core.dt, exact_hz)
    np.testing.assert_allclose(measured, exact_hz, rtol=5e-3)


def test_transfer_matrix_single_section_agrees_with_closed_form():
    length, od, id_, rho, ib = 1172.0, 0.127, 0.10861, 7983.0, 89.0
    sec = [{"length": length, "outer_diameter": od, "inner_diameter": id_, "density": rho}]
    c = np.sqrt(79.3e9 / rho)
    kl = clamped_bit_inertia_roots(rho * polar_moment(od, id_) * length / ib, 5)
    np.testing.assert_allclose(_core.natural_frequencies(sec, "clamped", 0.0, ib, 5), kl * c / length, rtol=1e-9)


def test_free_end_string_has_odd_quarter_wave_modes():
    # Clamped top, free bit (no inertia): ω_n = (2n−1)·π·c/(2L).
    length = 1000.0
    sec = [{"length": length, "outer_diameter": 0.127, "inner_diameter": 0.10861}]
    c = np.sqrt(79.3e9 / 7850.0)
    expected = (2 * np.arange(1, 5) - 1) * np.pi * c / (2 * length)
    np.testing.assert_allclose(_core.natural_frequencies(sec, "clamped", 0.0, 0.0, 4), expected, rtol=1e-9)
    with pytest.raises(ValueError, match="top"):
        _core.natural_frequencies(sec, "hinged", 0.0, 0.0, 4)
