"""Independent NumPy implementation of the torsional scheme of docs/numerics.md.

Written from the document only (not from cpp/), so that agreement with the C++ core is evidence that
both implement the documented scheme.  It is deliberately plain: interior nodes are vectorised with
numpy arrays, the two boundary nodes are solved with scalar Python code, and nothing is optimised
beyond that.  It is used by tests/core/test_agrees_with_numpy_reference.py (agreement on random cases) and by
benchmarks/bench_core.py (the "ratio against NumPy" figure).

Usage::

    ref = Reference(parameters, sections=None, side_friction_profile=None, start_time=0.0)
    ref.set_input("topdrive.motor_torque", 1e3)
    ref.step()
    ref.outputs()          # dict of the output names of the variable table
    simulate(parameters, n_steps, inputs={...})   # outputs per step as arrays

Parameter names are those of the variable table.  Missing parameters take the defaults of
``drillstring._core.variable_table()`` when the compiled package is importable (the table is the
public contract, so re-typing the defaults here would only let them drift apart).
"""

from __future__ import annotations

import math

import numpy as np

G_ACC = 9.80665  # standard gravity, as in docs/numerics.md

INPUT_NAMES = ("topdrive.motor_torque", "topdrive.speed_command", "bit.weight_on_bit")
OUTPUT_NAMES = (
    "topdrive.speed", "topdrive.torque", "bit.speed", "bit.torque", "topdrive.angle", "bit.angle",
    "string.twist", "side_friction.torque", "string.stuck_fraction", "bit.stuck", "string.energy",
)
INTEGER_PARAMETERS = ("topdrive.mode", "bit.model", "side_friction.model")


SLIDE_ON_MARGIN = 1e-9  # docs/numerics.md: sliding on needs s·R above f(0+) by more than round-off


def default_table():
    """(parameter defaults, input defaults) from the compiled variable table."""
    from drillstring import _core  # imported lazily: the reference itself needs only numpy

    params, inputs = {}, {}
    for v in _core.variable_table():
        if v["causality"] == "parameter":
            params[v["name"]] = int(v["start"]) if v["type"] == "Integer" else float(v["start"])
        elif v["causality"] == "input":
            inputs[v["name"]] = float(v["start"])
    return params, inputs


def _round_half_away(x: float) -> int:
    # The document says "round"; C/C++ std::round rounds halves away from zero, Python's round()
    # rounds halves to even.  Use the former (a tie is practically impossible with real lengths,
    # but the behaviour should not depend on the language).
    return int(math.floor(x + 0.5))


def _sgn(x: float) -> float:
    return 1.0 if x > 0.0 else (-1.0 if x < 0.0 else 0.0)


class Reference:
    """One instance of the scheme: grid, state, and the step n → n+1."""

    def __init__(self, parameters=None, sections=None, side_friction_profile=None, start_time=0.0,
                 defaults=None):
        if defaults is None:
            defaults = default_table()
        pdef, idef = defaults
        p = dict(pdef)
        for k, v in (parameters or {}).items():
            if k not in p:
                raise ValueError(f"unknown parameter {k!r}")
            p[k] = v
        for k in INTEGER_PARAMETERS:
            if k in p:
                p[k] = int(p[k])
        if p.get("side_friction.model", 0) != 0 and p["side_friction.transition_speed"] > 0.0:
            raise ValueError("side_friction.model: the reference implements the ramp law (0) only")
        self.p = p
        self.inputs = dict(idef)
        self.t0 = float(start_time)
        self._build_grid(sections, side_friction_profile)
        self.reset()

    # ------------------------------------------------------------------ grid
    def _sections(self, sections):
        p = self.p
        if sections is None:
            sections = [
                dict(name="pipe", length=p["pipe.length"], outer_diameter=p["pipe.outer_diameter"],
                     inner_diameter=p["pipe.inner_diameter"], density=p["material.density"],
                     shear_modulus=p["material.shear_modulus"]),
                dict(name="bha", length=p["bha.length"], outer_diameter=p["bha.outer_diameter"],
                     inner_diameter=p["bha.inner_diameter"], density=p["material.density"],
                     shear_modulus=p["material.shear_modulus"]),
            ]
        out = []
        for s in sections:
            if float(s["length"]) <= 0.0:
                continue  # "Sections of zero length are dropped."
            od, id_ = float(s["outer_diameter"]), float(s["inner_diameter"])
            rho, G, L = float(s["density"]), float(s["shear_modulus"]), float(s["length"])
            J = math.pi / 32.0 * (od ** 4 - id_ ** 4)
            c = math.sqrt(G / rho)
            out.append(dict(length=L, od=od, id=id_, rho=rho, J=J, c=c,
                            zeta=J * math.sqrt(G * rho), T=L / c,
                            area=math.pi / 4.0 * (od ** 2 - id_ ** 2)))
        if not out:
            raise ValueError("string has no section of positive length")
        return out

    def _build_grid(self, sections, profile):
        p = self.p
        secs = self._sections(sections)
        dt_target = p["solver.cell_length"] / max(s["c"] for s in secs)
        counts = [max(1, _round_half_away(s["T"] / dt_target)) for s in secs]
        # The total one-way travel time is exact on the grid: dt = ΣT / Σn.
        self.dt = sum(s["T"] for s in secs) / sum(counts)
        self.sections = secs
        self.counts = counts
        N = sum(counts)
        self.N = N

        zeta = np.empty(N)
        dx = np.empty(N)
        mid = np.empty(N)  # segment midpoint depths
        Fc = np.empty(N)
        Fd = np.empty(N)
        node_depth = np.empty(N + 1)
        j, top = 0, 0.0
        sin_inc = math.sin(p["well.inclination"])
        for s, n in zip(secs, counts):
            h = s["length"] / n
            k = np.arange(n)
            zeta[j:j + n] = s["zeta"]
            dx[j:j + n] = h
            node_depth[j:j + n] = top + h * k
            mid[j:j + n] = top + h * (k + 0.5)
            if profile is None:
                # Buoyed weight per metre times sin(inclination) is the normal force per metre; the
                # Coulomb torque per metre acts at the outer radius.
                w = (s["rho"] - p["mud.density"]) * G_ACC * s["area"]
                normal = w * sin_inc
                Fc[j:j + n] = p["side_friction.static_coefficient"] * normal * s["od"] / 2.0
                Fd[j:j + n] = p["side_friction.dynamic_coefficient"] * normal * s["od"] / 2.0
            j += n
            top += s["length"]
        node_depth[N] = top
        if profile is not None:
            xd = np.asarray(profile["depth"], float)
            # np.interp is linear inside and constant beyond the ends, as the document asks.
            Fc[:] = np.interp(mid, xd, np.asarray(profile["static"], float))
            Fd[:] = np.interp(mid, xd, np.asarray(profile["dynamic"], float))
        self.zeta, self.dx, self.depth = zeta, dx, node_depth
        self.seg_static, self.seg_dynamic = Fc, Fd

        # Node lumping: half of each adjacent segment (missing neighbours contribute nothing).
        half_s = 0.5 * dx * Fc
        half_d = 0.5 * dx * Fd
        Cs = np.zeros(N + 1)
        Cd = np.zeros(N + 1)
        Cs[:-1] += half_s
        Cs[1:] += half_s
        Cd[:-1] += half_d
        Cd[1:] += half_d
        kt = p["damping.viscous"]
        zsum = np.zeros(N + 1)
        zsum[:-1] += zeta
        zsum[1:] += zeta
        self.node_static, self.node_dynamic = Cs, Cd
        self.node_damping = kt * self.dt * zsum / 2.0

        # Pre-computed interior quantities (nodes 1..N-1) for the vectorised update.
        self._zl = zeta[:-1]            # ζ_{j-1}
        self._zr = zeta[1:]             # ζ_j
        self._Mi = self._zl + self._zr + self.node_damping[1:-1]
        self._Csi = Cs[1:-1]
        self._Cdi = Cd[1:-1]

    # ----------------------------------------------------------------- state
    def reset(self, start_time=None):
        if start_time is not None:
            self.t0 = float(start_time)
        O = float(self.p["initial.speed"])
        # Rigid rotation with zero torque: α = ζΩ0, β = −ζΩ0, on the lattice of step 0 (docs/numerics.md,
        # "One sublattice"): segment j carries α if node j is active (j even), else β; the other is 0.
        even = (np.arange(self.N) % 2) == 0
        self.a = np.where(even, self.zeta * O, 0.0)
        self.b = np.where(even, 0.0, -self.zeta * O)
        self.w = np.full(self.N + 1, O)
        self.top_pending = self.inputs["topdrive.motor_torque"]
        self.top_wave = 0.0
        self.bit_wave = 0.0
        self.top_angle = 0.0
        self.bit_angle = 0.0
        self.n = 0
        self._q_interior = np.zeros(max(self.N - 1, 0))
        self._q_top = self._q_bit = 0.0
        self._top_torque = self._bit_torque = 0.0
        self._out = dict(top_torque=0.0, bit_torque=0.0, side=0.0, bit_stuck=(O == 0.0))
        # Before the first step there is no node solve; report what the initial state implies: zero
        # torque everywhere, no friction reaction, stuck iff not rotating.
        self._stuck = np.full(self.N + 1, O == 0.0)

    @property
    def time(self):
        return self.t0 + self.n * self.dt

    def set_input(self, name, value):
        if name not in self.inputs:
            raise ValueError(f"unknown input {name!r}")
        self.inputs[name] = float(value)

    # ------------------------------------------------------- node friction law
    @staticmethod
    def _set_valued(M, R, Cs, f0, wprev, wc, root):
        """Scalar set-valued node law of docs/numerics.md.

        f0 = f(0+); root(r) solves M·u + f(u) = r for u > 0 given r > f(0+) (or r ≥ f_min).
        Returns (ω, Q, stuck).
        """
        if abs(R) <= Cs:
            if wprev == 0.0:
                return 0.0, R, True
            s = _sgn(wprev)
            r = s * R
            if r <= f0 * (1.0 + SLIDE_ON_MARGIN):  # no sliding root beyond round-off: sticks
                return 0.0, R, True
            u, fu = root(r)
            return s * u, s * fu, False
        s = _sgn(R)
        u, fu = root(abs(R))
        return s * u, s * fu, False

    @staticmethod
    def _side_root(M, Cs, Cd, wc):
        """Root of M·u + f(u) = r for the side-friction law f(u) = Cd + (Cs − Cd)·max(0, 1 − u/wc)
        (piecewise linear: solved branch by branch; works on numpy arrays too)."""
        def root(r):
            # The same floating-point expressions as the closed form of the spec, so that unstable
            # (velocity-weakening) cases do not amplify round-off differences between the codes.
            high = (r - Cd) * (1.0 / M)
            if wc <= 0.0:
                return high, Cd + 0.0 * high
            denom = M * wc - (Cs - Cd)
            inv_band = np.where(denom > 0.0, wc / np.where(denom > 0.0, denom, 1.0), 0.0)
            band = (r - Cs) * inv_band
            in_band = (r <= Cd + M * wc)
            u = np.where(in_band, band, high)
            fu = Cd + (Cs - Cd) * np.maximum(0.0, 1.0 - u / wc)
            if np.ndim(u) == 0:
                return float(u), float(fu)
            return u, fu
        return root

    @staticmethod
    def _bit_root(M, Cs, Cd, wc, WR, mu_s, mu_c, gamma):
        """Root of M·u + Cd + WR·(μc + (μs−μc)·exp(−γu)) = r, u > 0, by safeguarded Newton.

        Bracket [0, (r − f_min)/M] with f_min the infimum of f over u > 0.  The iteration is run to
        full double precision (not to a tolerance), so that the result does not depend on where the
        C++ core happens to stop.
        """
        dmu = mu_s - mu_c

        def side(u):  # side friction of the bit node's half-cell and its slope
            if wc > 0.0 and u < wc:
                return Cd + (Cs - Cd) * (1.0 - u / wc), -(Cs - Cd) / wc
            return Cd, 0.0

        def f(u):
            return side(u)[0] + WR * (mu_c + dmu * math.exp(-gamma * u))

        fmin = Cd + WR * min(mu_s, mu_c)

        def root(r):
            lo, hi = 0.0, max((r - fmin) / M, 0.0)
            u = hi
            for _ in range(200):
                e = math.exp(-gamma * u)
                side_u, side_slope = side(u)
                g = M * u + side_u + WR * (mu_c + dmu * e) - r
                if g > 0.0:
                    hi = u
                elif g < 0.0:
                    lo = u
                else:
                    break
                dg = M + side_slope - WR * dmu * gamma * e
                un = u - g / dg if dg > 0.0 else 0.5 * (lo + hi)
                if not (lo <= un <= hi):
                    un = 0.5 * (lo + hi)  # safeguard: bisect when Newton leaves the bracket
                if un == u or hi - lo <= 2e-16 * max(abs(hi), 1e-300):
                    u = un
                    break
                u = un
            return u, f(u)

        return root

    # ------------------------------------------------------------------ step
    def step(self, n=1):
        for _ in range(n):
            self._step()

    def _step(self):
        p = self.p
        dt, N = self.dt, self.N
        a, b, w = self.a, self.b, self.w
        wc = p["side_friction.transition_speed"]
        zeta = self.zeta
        # One sublattice: at step n+1 only the nodes with j + n + 1 even are solved; the others keep their
        # speed and reaction, and the lattice carries one wave per segment (the other entry 0).
        n1 = self.n + 1
        active = ((np.arange(N + 1) + n1) % 2) == 0
        h = 2.0 * dt  # the time between two updates of a node
        new_a = np.zeros_like(a)
        new_b = np.zeros_like(b)
        stuck = self._stuck.copy()
        w_int = w[1:-1].copy()

        # ---- interior nodes 1..N-1, vectorised -------------------------------------------------
        if N >= 2:
            alpha_in = a[:-1]          # a[j-1], j = 1..N-1
            beta_in = b[1:]            # b[j]
            R = alpha_in - beta_in
            M = self._Mi
            Cs, Cd = self._Csi, self._Cdi
            wprev = w[1:-1]
            may_stick = np.abs(R) <= Cs
            f0 = Cs if wc > 0.0 else Cd                 # f(0+) of the side-friction law
            s = np.where(may_stick, np.sign(wprev), np.sign(R))
            r = s * R
            stuck_i = may_stick & ((wprev == 0.0) | (r <= f0 * (1.0 + SLIDE_ON_MARGIN)))
            u, fu = self._side_root(M, Cs, Cd, wc)(np.where(stuck_i, np.abs(R) + Cs + 1.0, r))
            u_keep = u
            om = np.where(stuck_i, 0.0, s * u)
            act = active[1:-1]
            self._q_interior = np.where(act, np.where(stuck_i, R, s * fu), self._q_interior)
            new_a[1:] = np.where(act, beta_in + 2.0 * self._zr * om, 0.0)
            new_b[:-1] = np.where(act, alpha_in - 2.0 * self._zl * om, 0.0)
            stuck[1:-1] = np.where(act, stuck_i, stuck[1:-1])
            w_int = np.where(act, om, w_int)
            # Kept (by reference, no copy) for diagnosing a disagreement: how close each interior
            # node was to its stick/slip thresholds in the last step.
            self.last_interior = dict(R=R, Cs=Cs, Cd=Cd, M=M, wprev=wprev, u_keep=u_keep)

        # ---- top node 0 (active at even steps) ----------------------------------------------------
        top_on, bit_on = bool(active[0]), bool(active[N])
        if top_on:
            self._top_node(a, b, new_a, stuck, h)
        else:
            self.top_pending = self.inputs["topdrive.motor_torque"]
        if bit_on:
            self._bit_node(a, new_b, stuck, h)
        new_w = w.copy()
        new_w[1:-1] = w_int
        if top_on:
            new_w[0] = self._om0
        if bit_on:
            new_w[N] = self._omN
        self.a, self.b, self.w = new_a, new_b, new_w
        self.n = n1
        self._stuck = stuck
        self._out = dict(top_torque=self._top_torque, bit_torque=self._bit_torque,
                         side=float(self._q_top + self._q_interior.sum() + self._q_bit), bit_stuck=bool(stuck[N]))

    def _top_node(self, a, b, new_a, stuck, h):
        p = self.p
        wc = p["side_friction.transition_speed"]
        zeta = self.zeta
        mode = p["topdrive.mode"]
        w = self.w
        beta_top = b[0]
        z0 = zeta[0]
        d0 = self.node_damping[0]
        Cs0, Cd0 = self.node_static[0], self.node_dynamic[0]
        w_top_old = w[0]
        cmd = self.inputs["topdrive.speed_command"]
        if mode == 1:
            om0 = cmd
            Q0 = Cd0 * _sgn(cmd)
            st0 = (om0 == 0.0)
            top_torque = beta_top + z0 * om0 + Q0 + d0 * om0
        else:
            if mode == 0:
                I = p["topdrive.inertia"]
                # The inertia integrates the motor torque over both steps since its last update.
                tm = 0.5 * (self.top_pending + self.inputs["topdrive.motor_torque"])
                if I > 0.0:
                    M = I / h + z0 / 2.0 + d0
                    R = I * w_top_old / h + tm - 0.5 * (beta_top + self.top_wave)
                else:
                    M = z0 + d0
                    R = tm - beta_top
            else:
                ca = p["topdrive.coupling_damping"]
                M = z0 + d0 + ca
                R = ca * cmd - beta_top
            f00 = Cs0 if wc > 0.0 else Cd0
            om0, Q0, st0 = self._set_valued(M, R, Cs0, f00, w_top_old, wc, self._side_root(M, Cs0, Cd0, wc))
            self.last_top = dict(M=M, R=R, Cs=Cs0, f0=Cd0, wprev=w_top_old)
            if mode == 0:
                top_torque = beta_top + z0 * om0 + Q0 + d0 * om0
            else:
                top_torque = p["topdrive.coupling_damping"] * (cmd - om0)
        new_a[0] = beta_top + 2.0 * z0 * om0
        self.top_wave = beta_top + z0 * om0
        stuck[0] = st0
        self.top_angle += h * (w_top_old + om0) / 2.0
        self._om0, self._top_torque, self._q_top = om0, top_torque, Q0

    def _bit_node(self, a, new_b, stuck, h):
        p = self.p
        N, w = self.N, self.w
        wc = p["side_friction.transition_speed"]
        zeta = self.zeta
        alpha_bit = a[N - 1]
        zN = zeta[N - 1]
        dN = self.node_damping[N]
        IB = p["bit.inertia"]
        model = p["bit.model"]
        cb = p["bit.viscous_damping"] if model == 1 else 0.0
        w_bit_old = w[N]
        if IB > 0.0:
            M = IB / h + zN / 2.0 + dN + cb
            R = IB * w_bit_old / h + 0.5 * (alpha_bit + self.bit_wave)
        else:
            M = zN + dN + cb
            R = alpha_bit
        CsN, CdN = self.node_static[N], self.node_dynamic[N]
        if model == 1:
            WR = self.inputs["bit.weight_on_bit"] * p["bit.radius"]
            mu_s = p["bit.static_friction_coefficient"]
            mu_c = p["bit.coulomb_friction_coefficient"]
            cap_bit = WR * mu_s
            root = self._bit_root(M, CsN, CdN, wc, WR, mu_s, mu_c, p["bit.friction_decay"])
        else:
            WR = mu_s = mu_c = 0.0
            cap_bit = 0.0
            root = self._side_root(M, CsN, CdN, wc)
        Cs_tot = CsN + cap_bit
        f0 = (CsN if wc > 0.0 else CdN) + cap_bit  # f(0+): side law at rest, μ_b(0) = μ_s
        omN, QN, stN = self._set_valued(M, R, Cs_tot, f0, w_bit_old, wc, root)
        self.last_bit = dict(M=M, R=R, Cs=Cs_tot, f0=f0, wprev=w_bit_old, omega=omN)
        if stN:
            # Stuck: the reaction is shared in proportion to the static capacities.
            Q_bit = QN * cap_bit / Cs_tot if Cs_tot > 0.0 else 0.0
        elif model == 1:
            u = abs(omN)
            Q_bit = _sgn(omN) * WR * (mu_c + (mu_s - mu_c) * math.exp(-p["bit.friction_decay"] * u))
        else:
            Q_bit = 0.0
        bit_torque = cb * omN + Q_bit
        new_b[N - 1] = alpha_bit - 2.0 * zN * omN
        self.bit_wave = alpha_bit - zN * omN
        stuck[N] = stN
        self.bit_angle += h * (w_bit_old + omN) / 2.0
        self._omN, self._bit_torque, self._q_bit = omN, bit_torque, QN - Q_bit

    # --------------------------------------------------------------- outputs
    def energy(self):
        """string.energy of docs/numerics.md ("Energy").

        Waves: Σ dt(a² + b²)/(2ζ) (one of a, b is 0 in each segment).  A lumped inertia I stores
        ½·I·(ω + u·h/(2I))², h = 2·dt the time between its updates, with u the torque
        driving it through the waves (τ_m − τ_top,w for the top drive, only in topdrive.mode 0 where
        the top drive is an inertia; τ_bit,w for the bit) — the quantity the trapezoidal rule
        conserves, which differs from ½Iω² by O(dt).
        """
        p, dt = self.p, self.dt
        e = float(np.sum(dt * (self.a ** 2 + self.b ** 2) / (2.0 * self.zeta)))

        def lumped(inertia, omega, u):
            if inertia <= 0.0:
                return 0.0
            v = omega + u * 2.0 * dt / (2.0 * inertia)
            return 0.5 * inertia * v * v

        if p["topdrive.mode"] == 0:
            e += lumped(p["topdrive.inertia"], self.w[0],
                        self.inputs["topdrive.motor_torque"] - self.top_wave)
        return e + lumped(p["bit.inertia"], self.w[self.N], self.bit_wave)

    def _ahead(self):
        """Provisional updates of the end nodes inactive at this step, one step ahead, from the waves already on
        their way and the inputs held now; the state is left as it was (docs/numerics.md, "One sublattice")."""
        N, h = self.N, 2.0 * self.dt
        keep = dict(top_wave=self.top_wave, bit_wave=self.bit_wave, top_angle=self.top_angle,
                    bit_angle=self.bit_angle, _stuck=self._stuck.copy())
        top = bit = None
        scratch_a, scratch_b, stuck = np.zeros_like(self.a), np.zeros_like(self.b), self._stuck.copy()
        if self.n == 0:  # the initial state is reported as it is
            return None, None
        if self.n % 2 == 1:  # top inactive
            pending = self.top_pending
            self._top_node(self.a, self.b, scratch_a, stuck, h)
            self.top_pending = pending
            top = (self._om0, self._top_torque, self._q_top, self.top_angle)
        if (N + self.n) % 2 == 1:  # bit inactive
            self._bit_node(self.a, scratch_b, stuck, h)
            bit = (self._omN, self._bit_torque, self._q_bit, self.bit_angle)
        for k, v in keep.items():
            setattr(self, k, v)
        return top, bit

    def outputs(self):
        o = self._out
        N = self.N
        saved = (self._om0 if hasattr(self, "_om0") else None, self._top_torque, self._q_top,
                 self._omN if hasattr(self, "_omN") else None, self._bit_torque, self._q_bit)
        top, bit = self._ahead()
        self._om0, self._top_torque, self._q_top, self._omN, self._bit_torque, self._q_bit = saved
        w_top, tau_top, q_top, th_top = float(self.w[0]), float(o["top_torque"]), self._q_top, self.top_angle
        w_bit, tau_bit, q_bit, th_bit = float(self.w[N]), float(o["bit_torque"]), self._q_bit, self.bit_angle
        if top is not None:  # the mean of the last and the provisional next update
            w_top, tau_top, q_top, th_top = (0.5 * (w_top + top[0]), 0.5 * (tau_top + top[1]), 0.5 * (q_top + top[2]),
                                             0.5 * (th_top + top[3]))
        if bit is not None:
            w_bit, tau_bit, q_bit, th_bit = (0.5 * (w_bit + bit[0]), 0.5 * (tau_bit + bit[1]), 0.5 * (q_bit + bit[2]),
                                             0.5 * (th_bit + bit[3]))
        side = float(q_top + self._q_interior.sum() + q_bit)
        return {
            "topdrive.speed": w_top,
            "topdrive.torque": tau_top,
            "bit.speed": w_bit,
            "bit.torque": tau_bit,
            "topdrive.angle": th_top,
            "bit.angle": th_bit,
            "string.twist": th_top - th_bit,
            "side_friction.torque": side,
            "string.stuck_fraction": float(np.mean(self.w == 0.0)),
            "bit.stuck": 1.0 if w_bit == 0.0 else 0.0,
            "string.energy": self.energy(),
        }

    def run(self, n_steps, inputs=None, names=OUTPUT_NAMES):
        """Step n_steps times; return {name: array of n_steps} of the outputs after every step.

        inputs maps an input name to a constant or to a callable step_index -> value, evaluated
        before each step (the value is held during that step).
        """
        inputs = inputs or {}
        rec = {k: np.empty(n_steps) for k in names}
        for i in range(n_steps):
            for k, v in inputs.items():
                self.set_input(k, v(i) if callable(v) else v)
            self._step()
            o = self.outputs()
            for k in names:
                rec[k][i] = o[k]
        rec["time"] = self.t0 + self.dt * np.arange(1, n_steps + 1)
        return rec


def simulate(parameters, n_steps, inputs=None, sections=None, side_friction_profile=None):
    """Convenience wrapper: outputs per step of a fresh Reference."""
    return Reference(parameters, sections, side_friction_profile).run(n_steps, inputs)
