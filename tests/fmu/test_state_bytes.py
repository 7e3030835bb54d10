"""Serialized FMU states that cannot lie, in every FMU and both FMI versions: the framing (model
identifier, instantiation token, length, checksum) refuses corrupted bytes, every field is checked on
deserialisation (a forged state with a valid checksum is refused for what is inconsistent in it), a
refused state is an Error with the reason logged and the instance keeps its own state. The crash and the
endless doStep reproducers run in a subprocess with a timeout, so a regression fails the test, not the run."""

from __future__ import annotations

import struct
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from tests.helpers.fmu import VERSIONS, Fmu, expect_error
from tests.helpers.state_bytes import MODE_STEP, frame, patch, reseal, with_mode

ROOT = Path(__file__).resolve().parents[2]
MODELS = ("DrillString", "TopDriveController", "WobController")
DRILLSTRING_PARAMS = {"pipe.length": 1200.0, "bha.length": 150.0, "topdrive.mode": 1}
INPUTS = {"DrillString": {"topdrive.speed_command": 4.0},
          "TopDriveController": {"setpoint.speed": 5.0, "measured.speed": 4.5, "measured.torque": 1e3},
          "WobController": {"measured.bit_speed": 3.0}}
PARAMS = {"DrillString": DRILLSTRING_PARAMS, "TopDriveController": {"controller.sample_period": 0.01},
          "WobController": {}}


@pytest.fixture(scope="module")
def all_unpacked(_exported_fmus):
    return {m: {v: _exported_fmus(m, v)[1:] for v in VERSIONS} for m in MODELS}


def stepped(unpacked, version, model, steps=5):
    inst = Fmu(unpacked, version).init(PARAMS[model], INPUTS[model])
    for _ in range(steps):
        inst.step(0.01)
    return inst


def state_bytes(inst):
    s = inst.get_state()
    raw = bytes(inst.serialize(s))
    inst.free_state(s)
    return raw


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("version", VERSIONS)
def test_the_framing_names_the_model_and_the_length_and_checksum_fit(all_unpacked, model, version):
    inst = stepped(all_unpacked[model], version, model)
    raw = state_bytes(inst)
    f = frame(raw)
    assert model.encode() in raw[:f.mode_at]
    assert struct.unpack_from("<I", raw, f.mode_at)[0] == MODE_STEP
    assert struct.unpack_from("<Q", raw, f.length_at)[0] == len(raw) - f.payload_at
    assert reseal(raw) == raw  # the checksum is the one the helper computes
    inst.free()


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("version", VERSIONS)
def test_a_flipped_bit_or_a_changed_length_is_refused_and_the_instance_keeps_its_state(all_unpacked, model,
                                                                                       version):
    inst = stepped(all_unpacked[model], version, model)
    good = inst.get_state()
    raw = state_bytes(inst)
    out_name = inst.output_names[0]
    before = inst.get(out_name)
    rng = np.random.default_rng(15)
    positions = sorted(set(range(0, frame(raw).payload_at)) | set(rng.integers(0, len(raw), 40).tolist()))
    for pos in positions:
        b = bytearray(raw)
        b[pos] ^= 1 << int(rng.integers(0, 8))
        expect_error(inst, inst.deserialize, bytes(b), match="serialized")
    for bad in (raw[:-1], raw + b"\0", raw[:len(raw) // 2], b""):
        expect_error(inst, inst.deserialize, bad, match="serialized")
    # The refusals changed nothing of the instance: same values, and its own state restores and goes on.
    assert inst.get(out_name) == before
    inst.set_state(good)
    inst.step(0.01)
    assert np.isfinite(inst.get(out_name))
    inst.free()


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("version", VERSIONS)
def test_a_forged_mode_or_flag_is_refused_for_what_is_inconsistent(all_unpacked, model, version):
    inst = Fmu(all_unpacked[model], version)
    raw = state_bytes(inst)  # Instantiated: nothing built yet
    expect_error(inst, inst.deserialize, with_mode(raw, MODE_STEP, seal=False), match="checksum")
    expect_error(inst, inst.deserialize, with_mode(raw, MODE_STEP), match="is in Step Mode but has no")
    expect_error(inst, inst.deserialize, with_mode(raw, 16), match="has mode 16")
    expect_error(inst, inst.deserialize, with_mode(raw, 0xFFFFFFFF), match="has mode 4294967295")
    # the last byte of the payload is the "built" flag of an Instantiated state
    expect_error(inst, inst.deserialize, patch(raw, len(raw) - 1, "<B", 7), match="a flag: 0 or 1")
    inst.free()


REPRODUCER = textwrap.dedent("""
    import struct, sys
    from fmpy import read_model_description
    from tests.helpers.fmu import Fmu
    from tests.helpers.state_bytes import with_mode, patch
    from fmpy.fmi1 import FMICallException
    case, unzipdir, version = sys.argv[1], sys.argv[2], int(sys.argv[3])
    unpacked = {version: (unzipdir, read_model_description(unzipdir))}
    inst = Fmu(unpacked, version)
    def attempt(raw):
        try:
            s = inst.deserialize(raw)
        except FMICallException:
            return "refused"
        inst.set_state(s)
        inst.step(0.01, t=0.0)
        return "accepted"
    if case == "mode":  # a state of Instantiated mode, its mode set to Step Mode (4)
        s = inst.get_state()
        raw = bytes(inst.serialize(s))
        print(attempt(with_mode(raw, 4, seal=False)), attempt(with_mode(raw, 4)))
    else:  # a TopDriveController in Step Mode, its sample counter or first sample time forged
        inst.init({"controller.sample_period": 0.01}, {"setpoint.speed": 5.0})
        for _ in range(3):
            inst.step(0.01)
        s = inst.get_state()
        raw = bytes(inst.serialize(s))
        at = raw.index(b"DSCTRLS\\0")  # the controller's own bytes: magic, version, flags, samples, first time
        samples = patch(raw, at + 24, "<q", -2**63)
        first = patch(raw, at + 32, "<d", -1e300)
        print(attempt(samples), attempt(first))
    print("alive")
""")


def run_reproducer(case, unzipdir, version):
    r = subprocess.run([sys.executable, "-c", REPRODUCER, case, str(unzipdir), str(version)], cwd=ROOT,
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, f"exit {r.returncode}: {r.stderr[-2000:]}"
    return r.stdout.split()


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("version", VERSIONS)
def test_an_instantiated_state_with_its_mode_set_to_step_is_refused_not_a_crash_in_do_step(all_unpacked, model,
                                                                                           version):
    assert run_reproducer("mode", all_unpacked[model][version][0], version) == ["refused", "refused", "alive"]


@pytest.mark.parametrize("version", VERSIONS)
def test_a_controller_state_with_a_forged_sample_counter_or_first_time_is_refused_not_an_endless_do_step(
        all_unpacked, version):
    unzipdir = all_unpacked["TopDriveController"][version][0]
    assert run_reproducer("controller", unzipdir, version) == ["refused", "refused", "alive"]


@pytest.mark.parametrize("version", VERSIONS)
def test_a_drillstring_state_with_a_time_outside_its_step_is_refused(all_unpacked, version):
    inst = stepped(all_unpacked["DrillString"], version, "DrillString")
    raw = state_bytes(inst)
    # the last f64 of a Step Mode DrillString payload is the time past the last internal step
    for bad in (-1.0, 1e300, float("nan")):
        expect_error(inst, inst.deserialize, patch(raw, len(raw) - 8, "<d", bad), match="serialized FMU state")
    inst.free()
