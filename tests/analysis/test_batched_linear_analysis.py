"""The vectorised characteristic function and the batched root search give the answers of the scalar,
one-at-a-time ones; a sweep keeps its linear results (OUT/linear.json) and a resume reads them."""

import cmath
import json
from pathlib import Path

import numpy as np
import pytest

from drillstring.analysis import Line, StringModel, find_roots
from drillstring.analysis.roots import find_roots_batch
from drillstring.analysis.stability import default_strip, velocity_weakening_stabilities, velocity_weakening_stability
from drillstring.analysis.transfer import batch_determinant, pi_top

from .test_sweeps import write_sweep

LINES = [Line(3.2e3, 0.35, 1100.0), Line(1.1e4, 0.04, 120.0), Line(6.0e3, 0.08, 250.0)]


def models():
    """Strings of one to three sections under every kind of top, damped and undamped."""
    out = []
    for n in (1, 2, 3):
        lines = LINES[:n]
        out += [StringModel(lines, top="clamped", bit_inertia=40.0, bit_damping=-25.0, damping=0.3),
                StringModel(lines, top="free", top_inertia=500.0, bit_inertia=0.0, bit_damping=80.0),
                StringModel(lines, top=2000.0, top_inertia=10.0, bit_inertia=89.0, bit_damping=-40.0),
                StringModel(lines, top=pi_top(800.0, 300.0, 500.0), bit_inertia=89.0, damping=0.05),
                StringModel(lines, top=lambda s: 1500.0 + 0.0 * s, bit_inertia=5.0, bit_damping=3.0)]
    return out


def test_vectorised_determinant_equals_the_scalar_one_on_random_points():
    rng = np.random.default_rng(7)
    s = rng.uniform(-6.0, 3.0, 400) + 1j * rng.uniform(-80.0, 80.0, 400)
    s[:3] = [1e-7 + 0j, 2e-6 - 1e-6j, 0.5j]  # the series branch of sinh(u)/u near s = 0
    for m in models():
        vector = m.determinant(s)
        scalar = np.array([m.determinant_at(z) for z in s])
        np.testing.assert_allclose(vector, scalar, rtol=1e-12, atol=0.0)


def test_scalar_determinant_is_the_closed_form_of_a_clamped_uniform_string():
    # one lossless section, clamped top, free bit: Δ = cosh(sT), zero at s = iπ(2k+1)/(2T)
    m = StringModel([Line(2.0e3, 0.4, 1000.0)], top="clamped")
    for z in (0.3 + 2.0j, -1.0 + 7.5j):
        assert m.determinant_at(z) == pytest.approx(cmath.cosh(z * 0.4), rel=1e-13)


def test_batch_determinant_is_each_models_determinant():
    rng = np.random.default_rng(3)
    ms = models()
    k = rng.integers(0, len(ms), 600)
    s = rng.uniform(-5.0, 2.0, 600) + 1j * rng.uniform(-60.0, 60.0, 600)
    got = batch_determinant(ms)(s, k)
    expect = np.array([ms[int(i)].determinant_at(z) for i, z in zip(k, s)])
    np.testing.assert_allclose(got, expect, rtol=1e-12, atol=0.0)


def test_batched_roots_equal_the_roots_found_one_at_a_time():
    base = StringModel([LINES[0]], top=2000.0, bit_inertia=89.0)
    family = [base.with_(bit_damping=c) for c in (-300.0, -60.0, 0.0, 45.0, 400.0)]
    strips = [default_strip(m) for m in family]
    rects = [(a, b, -0.02 * c, c) for a, b, c in strips]
    batch = find_roots_batch(batch_determinant(family), rects, conjugate_symmetric=True)
    for m, rect, got in zip(family, rects, batch):
        alone = find_roots(m.determinant, rect, conjugate_symmetric=True)
        assert len(got) == len(alone) > 0
        np.testing.assert_allclose(got, alone, rtol=1e-12, atol=1e-12)


def test_gathered_determinant_is_the_determinant_at_the_gathered_points():
    rng = np.random.default_rng(11)
    pts = rng.uniform(-5.0, 2.0, 50) + 1j * rng.uniform(-60.0, 60.0, 50)
    index = rng.integers(0, 50, 700)
    for ms in ([m.with_(bit_damping=c) for m in models()[2:3] for c in (-300.0, 0.0, 45.0)], models()):
        F = batch_determinant(ms)  # one string (the shared chain) and many (the fallback)
        k = rng.integers(0, len(ms), 700)
        np.testing.assert_array_equal(F.gathered(pts, index, k), F(pts[index], k))


def test_shared_samples_give_the_roots_of_the_plain_batch_function():
    base = StringModel([LINES[0], LINES[1]], top=2000.0, bit_inertia=89.0, damping=0.05)
    family = [base.with_(bit_damping=c) for c in np.linspace(-400.0, 400.0, 9)]
    rects = [(a, b, -0.02 * c, c) for a, b, c in (default_strip(m) for m in family)]
    F = batch_determinant(family)
    calls = []

    def plain(s, k):  # F without F.gathered: every sample evaluated on its own
        calls.append(len(s))
        return F(s, k)

    shared = find_roots_batch(F, rects, conjugate_symmetric=True)
    alone = find_roots_batch(plain, rects, conjugate_symmetric=True)
    assert calls and all(len(r) > 0 for r in shared)
    for a, b in zip(shared, alone):
        np.testing.assert_array_equal(a, b)


def test_velocity_weakening_stabilities_equal_single_calls():
    from drillstring.case import load_case

    case = load_case(Path(__file__).parents[2] / "examples" / "saldivar_mondie.toml")
    points = [(case.parameters, omega, w, case.sections) for omega, w in ((10.0, 97347.0), (14.0, 40000.0),
                                                                          (6.5, 120000.0), (1.0, 2e6))]
    # other strings among them (each set of parameters is set up once), one of them invalid
    heavier = {**case.parameters, "bit.inertia": 150.0}
    points += [(heavier, 10.0, 97347.0, case.sections), (dict(case.parameters), 9.0, 97347.0, case.sections),
               ({**case.parameters, "bit.inertia": -1.0}, 10.0, 97347.0, case.sections),
               (heavier, 8.0, 60000.0, case.sections)]
    batch = velocity_weakening_stabilities(points)
    for (p, omega, w, secs), got in zip(points, batch):
        try:
            st, op = velocity_weakening_stability(p, omega, w, secs)
        except ValueError:  # no steady rotation: None in the batch
            assert got is None
            continue
        assert got is not None and got[0].unstable_count == st.unstable_count
        np.testing.assert_allclose(got[0].roots, st.roots, rtol=1e-12, atol=1e-12)
        assert got[1] == op
    assert batch[3] is None and batch[6] is None and batch[4] is not None


def _count_chain_calls(monkeypatch):
    calls = []
    original = StringModel.chain

    def counting(self, s):
        calls.append(np.size(s))
        return original(self, s)

    monkeypatch.setattr(StringModel, "chain", counting)
    return calls


def test_a_resumed_sweep_reads_its_linear_results_and_computes_none(tmp_path, monkeypatch):
    from drillstring.sweep import linear_boundary_grid, load_sweep, run_sweep

    sweep = load_sweep(write_sweep(tmp_path, linear="velocity_weakening"))
    out = tmp_path / "out"
    calls = _count_chain_calls(monkeypatch)
    first = run_sweep(sweep, out, serial=True, plot=True, linear_resolution=5)
    assert calls, "the first run computes the linear analysis"
    stored = json.loads((out / "linear.json").read_text())
    assert set(stored["points"]) == {"_".join(map(str, i)) for i in sweep.points()}
    assert np.asarray(stored["grids"]["5"]).shape == (5, 5)
    calls.clear()
    fresh = linear_boundary_grid(sweep, 5)[2]  # the stored boundary is the one computed afresh, to the bit
    assert calls
    np.testing.assert_array_equal(np.asarray(stored["grids"]["5"], dtype=float), fresh)
    calls.clear()
    again = run_sweep(sweep, out, serial=True, plot=True, linear_resolution=5)
    assert again.computed == 0 and calls == []  # nothing recomputed: not one evaluation of Δ
    np.testing.assert_array_equal(again.dataset["linear_growth_rate"].values, first.dataset["linear_growth_rate"].values)
    np.testing.assert_array_equal(again.dataset["linear_unstable_count"].values,
                                  first.dataset["linear_unstable_count"].values)
    # another resolution of the boundary: only that grid is computed, the points are read
    run_sweep(sweep, out, serial=True, plot=True, linear_resolution=3)
    assert 0 < len(calls)
    assert set(json.loads((out / "linear.json").read_text())["grids"]) == {"5", "3"}
    # without the map there is no boundary grid to compute
    calls.clear()
    run_sweep(sweep, out, serial=True, plot=False, linear_resolution=7)
    assert calls == [] and "7" not in json.loads((out / "linear.json").read_text())["grids"]


def test_linear_analysis_runs_on_the_cluster_with_the_simulations(tmp_path, monkeypatch):
    from dask.distributed import Client, LocalCluster

    from drillstring.sweep import load_sweep, run_sweep

    sweep = load_sweep(write_sweep(tmp_path, linear="velocity_weakening"))
    serial = run_sweep(sweep, tmp_path / "serial", serial=True, plot=True, linear_resolution=4)
    calls = _count_chain_calls(monkeypatch)  # counts in this process only, not on the workers
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0")
    try:
        with Client(cluster) as client:
            dist = run_sweep(sweep, tmp_path / "dask", client=client, plot=True, linear_resolution=4)
    finally:
        cluster.close()
    assert calls == []  # every Δ was evaluated on a worker (the map drew the stored boundary)
    np.testing.assert_array_equal(dist.dataset["linear_growth_rate"].values, serial.dataset["linear_growth_rate"].values)
    a = json.loads((tmp_path / "serial" / "linear.json").read_text())["grids"]["4"]
    b = json.loads((tmp_path / "dask" / "linear.json").read_text())["grids"]["4"]
    np.testing.assert_array_equal(np.asarray(a, dtype=float), np.asarray(b, dtype=float))
