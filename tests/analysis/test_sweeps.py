"""Simulation sweeps: Dask LocalCluster == serial, failed points recorded, resume computes only what is missing."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import drillstring as ds
from drillstring.sweep import load_dataset, load_sweep, run_sweep

EXAMPLES = Path(__file__).parents[2] / "examples"

SWEEP = """
[sweep]
name = "small"
base = "{base}"
metrics = ["stick_slip_severity", "bit_stuck_fraction", "bit_speed_mean"]
t_end = 12.0
analysis_window = [6.0, 12.0]
linear_boundary = "{linear}"

[sweep.set]
"solver.cell_length" = 20.0

[[sweep.axes]]
name = "bit.weight_on_bit"
values = {weights}

[[sweep.axes]]
name = "{second}"
values = {second_values}
"""


def write_sweep(tmp_path, weights="[40000.0, 97347.0]", second="topdrive.speed_command",
                second_values="[8.0, 10.0, 20.0]", linear="none", name="sweep.toml"):
    path = tmp_path / name
    path.write_text(SWEEP.format(base=(EXAMPLES / "saldivar_mondie.toml").as_posix(), weights=weights, second=second,
                                 second_values=second_values, linear=linear))
    return path


@pytest.fixture(scope="module")
def client():
    from dask.distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0")
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_local_cluster_equals_serial(tmp_path, client):
    sweep = load_sweep(write_sweep(tmp_path))
    serial = run_sweep(sweep, tmp_path / "serial", serial=True, plot=False)
    dask = run_sweep(sweep, tmp_path / "dask", client=client, plot=False)
    # the same code against a scheduler given by its address (what --scheduler tcp://host:8786 does)
    by_address = run_sweep(sweep, tmp_path / "address", scheduler=client.scheduler.address, plot=False)
    assert serial.computed == dask.computed == by_address.computed == 6 and serial.failed == dask.failed == 0
    for m in sweep.metrics:
        np.testing.assert_array_equal(serial.dataset[m].values, dask.dataset[m].values)
        np.testing.assert_array_equal(serial.dataset[m].values, by_address.dataset[m].values)
    # and both are the plain simulation of that point
    case = sweep.base.with_overrides({"bit.weight_on_bit": 97347.0, "topdrive.speed_command": 10.0})
    res = case.run()
    sev = res.summary(case.window())["stick_slip_severity"]
    assert dask.dataset["stick_slip_severity"].sel({"bit.weight_on_bit": 97347.0, "topdrive.speed_command": 10.0}).item() == sev
    # seed 002 inside the sweep: stick-slip at 97,347 N / 10 rad/s, much less at 20 rad/s (the start-up
    # transient of this short run has not died out yet)
    assert sev > 1.0
    assert dask.dataset["stick_slip_severity"].sel({"bit.weight_on_bit": 97347.0, "topdrive.speed_command": 20.0}).item() < sev / 2


def test_failed_point_is_recorded_and_the_rest_complete(tmp_path, client):
    sweep = load_sweep(write_sweep(tmp_path, second="pipe.length", second_values="[1172.0, -5.0]"))
    out = run_sweep(sweep, tmp_path / "out", client=client, plot=False)
    st = out.dataset["status"]
    assert out.failed == 2 and out.computed == 4
    bad = st.sel({"pipe.length": -5.0}).values
    assert list(bad) == ["failed", "failed"]
    err = str(out.dataset["error"].sel({"pipe.length": -5.0, "bit.weight_on_bit": 40000.0}).item())
    assert "pipe.length" in err and "ValueError" in err
    good = out.dataset["stick_slip_severity"].sel({"pipe.length": 1172.0}).values
    assert np.all(np.isfinite(good))
    doc = json.loads((tmp_path / "out" / "points" / "0_1.json").read_text())
    assert doc["status"] == "failed" and doc["overrides"] == {"bit.weight_on_bit": 40000.0, "pipe.length": -5.0}


def test_resume_computes_only_missing_points(tmp_path):
    sweep = load_sweep(write_sweep(tmp_path))
    first = run_sweep(sweep, tmp_path / "out", serial=True, plot=False)
    (tmp_path / "out" / "points" / "1_2.json").unlink()
    (tmp_path / "out" / "points" / "0_0.json").unlink()
    seen = []
    second = run_sweep(sweep, tmp_path / "out", serial=True, plot=False, progress=lambda d, t: seen.append((d, t)))
    assert second.computed == 2 and second.reused == 4
    assert seen == [(1, 2), (2, 2)]
    for m in sweep.metrics:
        np.testing.assert_array_equal(first.dataset[m].values, second.dataset[m].values)
    third = run_sweep(sweep, tmp_path / "out", serial=True, plot=False)
    assert third.computed == 0 and third.reused == 6
    # a different sweep is refused in the same directory
    other = load_sweep(write_sweep(tmp_path, weights="[50000.0]", name="other.toml"))
    with pytest.raises(ValueError, match="holds the points of a different sweep"):
        run_sweep(other, tmp_path / "out", serial=True, plot=False)


def test_dataset_round_trip_and_linear_columns(tmp_path):
    sweep = load_sweep(write_sweep(tmp_path, linear="velocity_weakening"))
    out = run_sweep(sweep, tmp_path / "out", serial=True, plot=True, linear_resolution=6)
    back = load_dataset(tmp_path / "out")
    for name in list(sweep.metrics) + ["status", "error", "linear_growth_rate"]:
        np.testing.assert_array_equal(back[name].values, out.dataset[name].values)
    assert list(back.dims) == ["bit.weight_on_bit", "topdrive.speed_command"]
    g = out.dataset["linear_growth_rate"].sel({"bit.weight_on_bit": 97347.0})
    assert g.sel({"topdrive.speed_command": 8.0}).item() > 0 > g.sel({"topdrive.speed_command": 10.0}).item()
    assert (tmp_path / "out" / "map.png").stat().st_size > 10000


def test_perturbed_start_growth_matches_linear_sign(tmp_path):
    text = write_sweep(tmp_path, weights="[97347.0]", second_values="[7.5, 9.0]").read_text()
    text = text.replace('metrics = ["stick_slip_severity", "bit_stuck_fraction", "bit_speed_mean"]',
                        'metrics = ["growth_rate", "bit_speed_mean"]\nstart = "perturbed_steady_state"\n'
                        'perturbation = 0.01').replace("t_end = 12.0", "t_end = 40.0").replace(
        "analysis_window = [6.0, 12.0]", "analysis_window = [0.0, 40.0]").replace('"solver.cell_length" = 20.0',
                                                                                   '"solver.cell_length" = 10.0')
    path = tmp_path / "pert.toml"
    path.write_text(text.replace('linear_boundary = "none"', 'linear_boundary = "velocity_weakening"'))
    out = run_sweep(load_sweep(path), tmp_path / "out", serial=True, plot=False)
    g = out.dataset["growth_rate"].values.ravel()
    lin = out.dataset["linear_growth_rate"].values.ravel()
    assert g[0] > 0 and lin[0] > 0 and g[1] < 0 and lin[1] < 0


def test_sweep_file_errors(tmp_path):
    p = write_sweep(tmp_path)
    p.write_text(p.read_text().replace("metrics =", "metrix ="))
    with pytest.raises(ValueError, match=r"unknown key 'sweep.metrix'.*did you mean 'metrics'"):
        load_sweep(p)
    p = write_sweep(tmp_path, second="bit.speed")
    with pytest.raises(ValueError, match="'bit.speed' is an output"):
        load_sweep(p)
    p = write_sweep(tmp_path, second="topdrive.sped_command")
    with pytest.raises(ValueError, match="topdrive.sped_command"):
        load_sweep(p)
    p = write_sweep(tmp_path)
    p.write_text(p.read_text().replace('"bit_speed_mean"]', '"rop"]'))
    sw = load_sweep(p)
    out = run_sweep(sw, tmp_path / "rop", serial=True, plot=False)  # no axial outputs in this build
    if "rop" not in [n.replace(".", "_") for n in ds.output_names()] and "bit.rate_of_penetration" not in ds.output_names():
        assert out.failed == 6
        assert "metric 'rop': needs one of the outputs" in str(out.dataset["error"].values[0, 0])


def test_cli_map(tmp_path):
    path = write_sweep(tmp_path, linear="velocity_weakening")
    exe = [sys.executable, "-m", "drillstring"]
    r = subprocess.run(exe + ["map", str(path), "--out", str(tmp_path / "m"), "--serial", "--linear-resolution", "5",
                              "--no-progress"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "6 points (6 computed, 0 already on disk, 0 failed)" in r.stdout
    for f in ("map.png", "summary.json", "base_case.toml", "points/0_0.json"):
        assert (tmp_path / "m" / f).exists(), f
    assert json.loads((tmp_path / "m" / "summary.json").read_text())["executor"] == "serial"
    r = subprocess.run(exe + ["map", str(path), "--out", str(tmp_path / "m"), "--serial", "--no-plot"],
                       capture_output=True, text=True)
    assert "0 computed, 6 already on disk" in r.stdout
    # nothing was computed, so no executor ran (none is named)
    assert " on serial" not in r.stdout and " on LocalCluster" not in r.stdout
    assert json.loads((tmp_path / "m" / "summary.json").read_text())["executor"] == "nothing computed"
    bad = tmp_path / "bad.toml"
    bad.write_text(path.read_text().replace("values = [8.0, 10.0, 20.0]", "values = [8.0, 'x']"))
    r = subprocess.run(exe + ["map", str(bad), "--out", str(tmp_path / "b"), "--serial"], capture_output=True, text=True)
    assert r.returncode == 2 and "drillstring: error:" in r.stderr and "sweep.axes[1].values" in r.stderr


def test_example_sweeps_load_and_their_seed_point_runs():
    from drillstring.sweep import evaluate_point

    sm = load_sweep(EXAMPLES / "sweeps" / "saldivar_mondie_sweep.toml")
    assert sm.shape == (10, 10) and sm.base.name == "saldivar_mondie" and sm.linear_boundary == "velocity_weakening"
    seed = {"bit.weight_on_bit": 97347.0, "topdrive.speed_command": 10.0}
    r = evaluate_point(sm.base, seed, sm.metrics, sm.start)
    assert r["status"] == "ok" and r["metrics"]["stick_slip_severity"] > 1.5  # seed 002, Fig. 2: stick-slip
    lin = load_sweep(EXAMPLES / "sweeps" / "saldivar_mondie_linear_sweep.toml")
    assert lin.start == "perturbed_steady_state" and lin.shape == (9, 11)
    r = evaluate_point(lin.base, seed, ["growth_rate"], lin.start, lin.perturbation)
    assert r["status"] == "ok" and r["metrics"]["growth_rate"] < 0  # ... although steady rotation is stable there


def test_three_axes(tmp_path):
    text = write_sweep(tmp_path, weights="[60000.0]", second_values="[10.0, 20.0]").read_text()
    text += '\n[[sweep.axes]]\nname = "bit.inertia"\nvalues = [50.0, 89.0]\n'
    path = tmp_path / "three.toml"
    path.write_text(text)
    out = run_sweep(load_sweep(path), tmp_path / "out", serial=True)
    assert out.dataset["stick_slip_severity"].shape == (1, 2, 2) and out.computed == 4
    assert "map" not in out.files  # a heat map needs exactly two axes
    assert list(out.dataset.dims) == ["bit.weight_on_bit", "topdrive.speed_command", "bit.inertia"]
