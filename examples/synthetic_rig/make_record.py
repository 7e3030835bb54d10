"""Make the synthetic rig record ``record.csv`` from ``truth.toml`` (run: python make_record.py).

No public field record with a permissive licence is at hand, so the example data are made by the model
itself from documented "true" parameters (truth.toml: mu_s = 0.45, mu_d = 0.225, k_t = 0.1 1/s,
transition speed 0.5 rad/s, the ramp law side_friction.model = 0) and recorded the way a rig records
(drillstring.data.synthetic):

* surface channels at 5 Hz, each on its own jittered stamps (+-20 ms), logged with a 0.2 s delay:
  SRPM (top-drive speed, rpm, quantised to 0.5 rpm), STOR (surface torque, kN.m, 1 % Gaussian noise),
  HKLD (hook load, klbf, 0.2 % noise);
* no surface sample for 2 s (t = 60 s to 62 s);
* a downhole memory channel DRPM (bit speed, rpm, quantised to 0.5 rpm) at 1 Hz on the tool's own clock
  (0.37 s after each surface second).

The noise has a fixed seed, so the file is the same on every run. Load it with::

    rig = drillstring.data.load_csv("record.csv", columns=COLUMNS)

A second, shorter record ``record_plateaus.csv`` (start-up to 120 RPM, plateaus at 120 and 160 RPM,
no stick-slip) shows what a record without a stick-slip phase cannot tell (docs/estimation.md).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import drillstring as ds
from drillstring.data.synthetic import Recording, rig_record, write_rig_csv

HERE = Path(__file__).resolve().parent
SEED = 11
COLUMNS = {"SRPM": "topdrive.speed", "STOR": "topdrive.torque", "HKLD": "hook.load", "DRPM": "bit.speed"}
RIG_UNITS = {"topdrive.speed": ("SRPM", "rpm"), "topdrive.torque": ("STOR", "kN.m"),
             "hook.load": ("HKLD", "klbf"), "bit.speed": ("DRPM", "rpm")}
RECORDING = Recording(gap=(60.0, 62.0))
# Start-up to 120 RPM in 15 s, 120 RPM to 70 s, up to 160 RPM in 5 s, 160 RPM to 110 s.
PLATEAUS = {"times": [0.0, 15.0, 70.0, 75.0], "values": [0.0, 12.566370614359172, 12.566370614359172,
                                                        16.755160819145562]}


def make(case: ds.Case, path: Path, recording: Recording = RECORDING, seed: int = SEED) -> Path:
    truth = case.run()
    return write_rig_csv(rig_record(truth, recording, seed=seed, source=path.name), path, RIG_UNITS)


def main() -> None:
    truth = ds.load_case(HERE / "truth.toml")
    print("wrote", make(truth, HERE / "record.csv"))
    plateaus = dataclasses.replace(truth, name="synthetic_rig_plateaus", t_end=110.0, analysis_window=None,
                                   inputs={"topdrive.speed_command": PLATEAUS})
    print("wrote", make(plateaus, HERE / "record_plateaus.csv", dataclasses.replace(RECORDING, gap=None)))


if __name__ == "__main__":
    main()
