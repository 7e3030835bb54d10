"""Frequency-domain analysis and linear stability of drill strings (docs/analysis.md).

- :mod:`.transfer`: exact transfer functions of a multi-section string (torsional or axial) between any
  top impedance Z_L(s) and a bit end; frequency responses, Bode plots, natural frequencies, mode shapes,
  the lumped comparison.
- :mod:`.roots`: zeros of analytic functions in a rectangle (argument principle + Newton).
- :mod:`.stability`: linear stability of the velocity-weakening bit and of the regenerative bit-rock
  loop (G_a + G_t = 1), Nyquist plots, stability maps, simulations from a perturbed steady state.
"""

from .roots import RootFindingError, count_zeros, find_roots, rightmost_roots
from .stability import (BitRock, OperatingPoint, RegenerativeLoop, Stability, boundary_on_line, linearized_model,
                        map_plot, nyquist_plot, operating_point, perturbed_steady_state, simulated_growth,
                        stability_map, stability_of, velocity_weakening_stability)
from .transfer import (Line, LumpedModel, StringModel, axial_lines, bode_plot, compare_lumped, pi_top, section_matrix,
                       torsional_lines)

__all__ = [
    "BitRock", "Line", "LumpedModel", "OperatingPoint", "RegenerativeLoop", "RootFindingError", "Stability",
    "StringModel", "axial_lines", "bode_plot", "boundary_on_line", "compare_lumped", "count_zeros", "find_roots",
    "linearized_model", "map_plot", "nyquist_plot", "operating_point", "perturbed_steady_state", "pi_top",
    "rightmost_roots", "section_matrix", "simulated_growth", "stability_map", "stability_of", "torsional_lines",
    "velocity_weakening_stability",
]
