"""A resumed sweep with everything on disk computes nothing, starts no cluster and leaves its dataset and
map as they are; anything that changes what they are made from makes them again."""

import dataclasses
import json
import os
import subprocess
import sys

import numpy as np

from drillstring.sweep import load_sweep, run_sweep
from drillstring.sweep.outputs import OUTPUTS_FILE

from .test_sweeps import write_sweep

# Run in a fresh interpreter, so that its modules are those of the resume alone. A cluster, a simulation
# or an evaluation of Δ raises; the modules of xarray, matplotlib and dask must not be imported at all.
RESUME = """
import json, sys
import drillstring.sweep.runner as runner
from drillstring.analysis.transfer import StringModel
from drillstring.sweep import load_sweep, run_sweep

def refuse(what):
    def f(*args, **kwargs):
        raise AssertionError(what)
    return f

runner._make_client = refuse("a cluster was started")
runner.evaluate_point = refuse("a point was simulated")
StringModel.chain = refuse("the characteristic function was evaluated")
res = run_sweep(load_sweep(sys.argv[1]), sys.argv[2], linear_resolution=4)  # not serial: Dask if anything ran
heavy = sorted({m.split(".")[0] for m in sys.modules} & {"dask", "distributed", "xarray", "matplotlib", "pandas"})
print(json.dumps({"computed": res.computed, "reused": res.reused, "failed": res.failed, "files": res.files,
                  "first_failure": res.first_failure, "heavy": heavy}))
"""


def _stamps(files):
    return {name: os.stat(path).st_mtime_ns if os.path.exists(path) else None for name, path in files.items()}


def test_a_resume_with_everything_on_disk_computes_nothing_and_rewrites_nothing(tmp_path):
    path = write_sweep(tmp_path, linear="velocity_weakening")
    sweep = load_sweep(path)
    out = tmp_path / "out"
    first = run_sweep(sweep, out, serial=True, plot=True, linear_resolution=4)
    assert set(first.files) >= {"dataset", "map"} and (out / OUTPUTS_FILE).exists()
    before = _stamps(first.files)
    r = subprocess.run([sys.executable, "-c", RESUME, str(path), str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    got = json.loads(r.stdout)
    assert got["computed"] == 0 and got["reused"] == 6 and got["failed"] == 0 and got["first_failure"] == ""
    assert got["heavy"] == []
    assert got["files"] == first.files
    assert _stamps(first.files) == before  # neither the dataset nor the map was written again
    # the dataset of a resume is the one on disk, read when asked for: the same as the first run's
    again = run_sweep(sweep, out, serial=True, plot=True, linear_resolution=4)
    assert again.computed == 0 and _stamps(first.files) == before
    for name in list(sweep.metrics) + ["status", "error", "wall_time", "linear_growth_rate", "linear_unstable_count"]:
        np.testing.assert_array_equal(again.dataset[name].values, first.dataset[name].values)


def test_what_the_outputs_are_made_of_changing_makes_them_again(tmp_path):
    sweep = load_sweep(write_sweep(tmp_path, linear="velocity_weakening"))
    out = tmp_path / "out"
    files = run_sweep(sweep, out, serial=True, plot=True, linear_resolution=4).files

    def rewritten(**kwargs):
        before = _stamps(files)
        res = run_sweep(kwargs.pop("sweep", sweep), out, serial=True, plot=True, linear_resolution=4, **kwargs)
        assert res.files == files
        return {name for name, t in _stamps(files).items() if t != before[name]}

    assert rewritten() == set()
    (out / "map.png").unlink()  # a file missing
    assert rewritten() == {"dataset", "map"} and (out / "map.png").exists()
    os.utime(files["dataset"], ns=(1, 1))  # a file replaced
    assert rewritten() == {"dataset", "map"}
    assert rewritten(sweep=dataclasses.replace(sweep, plot_metric="bit_speed_mean")) == {"dataset", "map"}
    assert rewritten() == {"dataset", "map"}  # and back
    (out / "points" / "1_2.json").unlink()  # a point to compute again
    assert rewritten() == {"dataset", "map"}
    lin = json.loads((out / "linear.json").read_text())
    del lin["grids"]["4"]  # the boundary to compute again
    (out / "linear.json").write_text(json.dumps(lin))
    assert rewritten() == {"dataset", "map"}
    assert "4" in json.loads((out / "linear.json").read_text())["grids"]
    assert rewritten() == set()
    # without the map: the dataset alone is made again (its key no longer has the map), then left alone
    before = _stamps(files)
    res = run_sweep(sweep, out, serial=True, plot=False, linear_resolution=4)
    assert "map" not in res.files and _stamps(files)["dataset"] != before["dataset"]
    before = _stamps(files)
    assert run_sweep(sweep, out, serial=True, plot=False, linear_resolution=4).files == res.files
    assert _stamps(files) == before


def test_a_resume_reports_the_failures_on_disk(tmp_path):
    sweep = load_sweep(write_sweep(tmp_path, second="pipe.length", second_values="[1172.0, -5.0]"))
    out = tmp_path / "out"
    first = run_sweep(sweep, out, serial=True, plot=True)
    again = run_sweep(sweep, out, serial=True, plot=True)
    assert again.computed == 0 and again.failed == first.failed == 2
    status, error = first.dataset["status"].values.ravel(), first.dataset["error"].values.ravel()
    expect = next(e for s, e in zip(status, error) if s == "failed")
    assert again.first_failure == first.first_failure == expect and "pipe.length" in expect
