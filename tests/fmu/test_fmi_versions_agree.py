"""The FMI 2.0 and FMI 3.0 builds of each model are one model behind two C APIs: the same call sequence
(parameters, initialisation, doSteps with changing inputs and a communication step that is no multiple
of the internal one) gives the same outputs to the last bit and the same serialized FMU state bytes,
and the state serialized by one version restores into the other and continues the same."""

from __future__ import annotations

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

import drillstring.fmu as dfmu

# Per model: parameters away from their defaults, so that every output moves with the inputs.
PARAMETERS = {
    "DrillString": {},
    "TopDriveController": {},
    "WobController": {"wob.gain": 2000.0},
    "AutoDriller": {"autodriller.sample_period": 0.001},
}
STEP = 0.0037  # s: not a multiple of the DrillString's internal step, so its outputs are interpolated
STEPS = 8


class Run:
    """One instance of one FMI version, driven through fmpy's slaves by variable name."""

    def __init__(self, path, version):
        self.version = version
        self.md = read_model_description(str(path))
        self.vars = {v.name: v for v in self.md.modelVariables}
        cls = FMU2Slave if version == 2 else FMU3Slave
        self.fmu = cls(guid=self.md.guid, unzipDirectory=extract(str(path)),
                       modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=f"v{version}")
        self.fmu.instantiate()
        self.t = 0.0

    def names(self, causality):
        return [v.name for v in self.md.modelVariables if v.causality == causality and v.type in ("Real", "Float64")]

    def set(self, values):
        setr = self.fmu.setReal if self.version == 2 else self.fmu.setFloat64
        for name, x in values.items():
            setr([self.vars[name].valueReference], [x])

    def get(self, names):
        getr = self.fmu.getReal if self.version == 2 else self.fmu.getFloat64
        return getr([self.vars[n].valueReference for n in names])

    def init(self, parameters):
        self.set(parameters)
        if self.version == 2:
            self.fmu.setupExperiment(startTime=0.0)
            self.fmu.enterInitializationMode()
        else:
            self.fmu.enterInitializationMode(startTime=0.0)
        self.fmu.exitInitializationMode()

    def step(self, inputs):
        self.set(inputs)
        self.fmu.doStep(currentCommunicationPoint=self.t, communicationStepSize=STEP)
        self.t += STEP

    def state_bytes(self):
        s = self.fmu.getFMUstate() if self.version == 2 else self.fmu.getFMUState()
        raw = bytes(self.fmu.serializeFMUstate(s) if self.version == 2 else self.fmu.serializeFMUState(s))
        (self.fmu.freeFMUstate if self.version == 2 else self.fmu.freeFMUState)(s)
        return raw

    def restore(self, raw, t):
        if self.version == 2:
            s = self.fmu.deSerializeFMUstate(raw)
            self.fmu.setFMUstate(s)
            self.fmu.freeFMUstate(s)
        else:
            s = self.fmu.deserializeFMUState(raw)
            self.fmu.setFMUState(s)
            self.fmu.freeFMUState(s)
        self.t = t

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def inputs_at(k, names):
    """Inputs that change every step, each its own value."""
    return {n: 0.4 * (j + 1) + 0.15 * k for j, n in enumerate(names)}


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("versions")
    return {(m, v): dfmu.export(d / f"{m}{v}.fmu", fmi_version=v, model=m) for m in dfmu.MODELS for v in (2, 3)}


def run(path, version, model, steps):
    r = Run(path, version)
    r.init(PARAMETERS[model])
    inputs, outputs = r.names("input"), r.names("output")
    rows = []
    for k in range(steps):
        r.step(inputs_at(k, inputs))
        rows.append(r.get(outputs))
    return r, rows


@pytest.mark.parametrize("model", dfmu.MODELS)
def test_fmi2_and_fmi3_builds_give_the_same_outputs_and_the_same_state_bytes(files, model):
    r2, rows2 = run(files[(model, 2)], 2, model, STEPS)
    r3, rows3 = run(files[(model, 3)], 3, model, STEPS)
    assert r2.names("output") == r3.names("output") and r2.names("output")
    assert rows2 == rows3  # exactly, every output of every step
    # The sequence reaches the outputs: some output moves from step to step (so equality says something).
    assert any(a != b for a, b in zip(rows2[0], rows2[-1])), rows2
    state2, state3 = r2.state_bytes(), r3.state_bytes()
    assert len(state2) > 64 and state2 == state3
    r2.free(), r3.free()


@pytest.mark.parametrize("model", dfmu.MODELS)
def test_a_state_serialized_by_one_fmi_version_restores_into_the_other_and_continues_the_same(files, model):
    half = STEPS // 2
    r2, _ = run(files[(model, 2)], 2, model, half)
    saved, t = r2.state_bytes(), r2.t
    inputs, outputs = r2.names("input"), r2.names("output")
    expected = []
    for k in range(half, STEPS):
        r2.step(inputs_at(k, inputs))
        expected.append(r2.get(outputs))
    # A fresh FMI 3 instance, initialised differently, takes the FMI 2 state and continues the same.
    r3 = Run(files[(model, 3)], 3)
    r3.init({})
    r3.restore(saved, t)
    got = []
    for k in range(half, STEPS):
        r3.step(inputs_at(k, inputs))
        got.append(r3.get(outputs))
    assert got == expected
    assert r3.state_bytes() == r2.state_bytes()
    r2.free(), r3.free()
