"""Shared helpers for the physics tests: exact reference answers computed independently of the core."""
import math

import numpy as np

# Saldivar & Mondié (seed 002): L = 1172 m, G = 79.3 GPa, J = 1.19e-5 m^4 (5" 19.5 lb/ft pipe),
# I = ρJ = 0.095 kg·m, c_a = 2000 N·m·s/rad, bit: R_b = 0.155575 m, c_b = 0.03, μ_cb = 0.5, μ_sb = 0.8,
# γ_b/v_f = 0.9 s/rad; bit inertia 89 kg·m² as used in that line of work.
SALDIVAR_MONDIE = {
    "topdrive.mode": 2,
    "topdrive.coupling_damping": 2000.0,
    "pipe.length": 1172.0,
    "bha.length": 0.0,
    "pipe.outer_diameter": 0.127,
    "pipe.inner_diameter": 0.10861,
    "material.density": 0.095 / 1.19e-5,
    "material.shear_modulus": 79.3e9,
    "bit.inertia": 89.0,
    "bit.model": 1,
    "bit.radius": 0.155575,
    "bit.viscous_damping": 0.03,
    "bit.coulomb_friction_coefficient": 0.5,
    "bit.static_friction_coefficient": 0.8,
    "bit.friction_decay": 0.9,
    "well.inclination": 0.0,
    "damping.viscous": 0.0,
}


def polar_moment(od, id_):
    return math.pi / 32.0 * (od**4 - id_**4)


def clamped_bit_inertia_roots(rhs, count):
    """Roots x = kL of x·tan(x) = rhs (> 0), one in each branch ((n−1)π, (n−½)π), by bisection."""
    roots = []
    for n in range(count):
        lo, hi = n * math.pi + 1e-12, n * math.pi + math.pi / 2 - 1e-12
        f = lambda x: x * math.tan(x) - rhs  # noqa: E731
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if f(mid) > 0.0:
                hi = mid
            else:
                lo = mid
        roots.append(0.5 * (lo + hi))
    return np.array(roots)


def spectral_peaks(signal, dt, near, rel_window=0.08):
    """Frequencies [Hz] of the largest spectral peak near each of `near` [Hz]: Hann window, zero padding,
    parabolic interpolation of the log magnitude."""
    x = np.asarray(signal, float) - np.mean(signal)
    n = len(x)
    pad = 8 * (1 << int(math.ceil(math.log2(n))))
    spec = np.abs(np.fft.rfft(x * np.hanning(n), pad))
    freqs = np.fft.rfftfreq(pad, dt)
    out = []
    for f0 in near:
        band = np.where((freqs > f0 * (1 - rel_window)) & (freqs < f0 * (1 + rel_window)))[0]
        k = band[np.argmax(spec[band])]
        a, b, c = np.log(spec[k - 1 : k + 2])
        shift = 0.5 * (a - c) / (a - 2 * b + c)
        out.append(freqs[k] + shift * (freqs[1] - freqs[0]))
    return np.array(out)


def stick_slip_severity(bit_speed):
    """(max − min)/(2·mean) of the bit speed: the usual field measure of stick-slip."""
    w = np.asarray(bit_speed, float)
    return (w.max() - w.min()) / (2.0 * w.mean())
