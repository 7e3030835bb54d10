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

A third, ``record_stick_band.csv``, is the same string under the seeds' stick-band law
(``side_friction.model = 1``, truth otherwise as truth.toml) over 450 s: start-up to 120 RPM, steady
plateaus at 120, 240 and again 120 RPM, then 30 RPM, where it sticks and slips; calibrating
``start_stick_band.toml`` on it gives back mu_s, mu_d and k_t (docs/estimation.md).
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


# Start-up to 120 RPM in 15 s, 120 RPM to 60 s, 240 RPM from 65 to 95 s, 120 RPM from 100 to 130 s, then
# down to 30 RPM (stick-slip) in 5 s, to 450 s.
STICK_BAND = {"times": [0.0, 15.0, 60.0, 65.0, 95.0, 100.0, 130.0, 135.0, 450.0],
              "values": [0.0, 12.566370614359172, 12.566370614359172, 25.132741228718345, 25.132741228718345,
                         12.566370614359172, 12.566370614359172, 3.141592653589793, 3.141592653589793]}


def stick_band(truth: ds.Case) -> ds.Case:
    """The truth under the stick-band law with the programme of record_stick_band.csv."""
    params = dict(truth.parameters)
    params["side_friction.model"] = 1
    return dataclasses.replace(truth, name="synthetic_rig_stick_band", t_end=450.0, analysis_window=None,
                               parameters=params, inputs={"topdrive.speed_command": STICK_BAND}).validate()


def make(case: ds.Case, path: Path, recording: Recording = RECORDING, seed: int = SEED) -> Path:
    truth = case.run()
    return write_rig_csv(rig_record(truth, recording, seed=seed, source=path.name), path, RIG_UNITS)


def main() -> None:
    truth = ds.load_case(HERE / "truth.toml")
    print("wrote", make(truth, HERE / "record.csv"))
    plateaus = dataclasses.replace(truth, name="synthetic_rig_plateaus", t_end=110.0, analysis_window=None,
                                   inputs={"topdrive.speed_command": PLATEAUS})
    print("wrote", make(plateaus, HERE / "record_plateaus.csv", dataclasses.replace(RECORDING, gap=None)))
    print("wrote", make(stick_band(truth), HERE / "record_stick_band.csv"))


if __name__ == "__main__":
    main()
