"""The FMI state machine of every FMU binary follows its table (fmu/src/fmi/call_modes.hpp): each function
of the table, called in each of the five instance modes, is refused with Error and the logged message
"<function>: not allowed in <mode>" exactly in the modes its row does not list, and never refused for
the mode in the modes it lists. Every other function the FMI header declares (beyond instantiation,
freeing and the version queries) is refused as "not supported" in every mode.

The table is read from the source, so a row added there is checked here; a function this test does not
know how to call fails the test until its arguments are added to ``arguments``. The calls go straight
through ctypes with empty arguments (no value references, NULL arrays): the mode is checked before any
argument."""

from __future__ import annotations

import ctypes
import re
from ctypes import POINTER, c_bool, c_char_p, c_double, c_int, c_size_t, c_uint32, c_void_p, byref
from pathlib import Path

import pytest
import fmpy
from fmpy import extract, read_model_description
from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions,
                       fmi2CallbackLoggerTYPE)
from fmpy.fmi3 import fmi3LogMessageCallback

import drillstring.fmu as dfmu

ROOT = next(p for p in Path(__file__).resolve().parents if (p / "fmu" / "src" / "fmi" / "call_modes.hpp").is_file())
TABLE = ROOT / "fmu" / "src" / "fmi" / "call_modes.hpp"

# The modes as the FMU names them in its messages (to_string(Mode), fmu/src/fmi/instance_base.cpp), by the
# names of their bits in the table.
MODES = {
    "kInstantiated": "Instantiated",
    "kInitialization": "Initialization Mode",
    "kStep": "Step Mode",
    "kTerminated": "Terminated",
    "kError": "Error (after a failed call)",
}


def read_table():
    """{function: set of mode names it is allowed in}, from the rows `{"fmiX...", kA | kB},`."""
    rows = re.findall(r'^\s*\{"(fmi[23]\w+)",\s*([\w\s|]+)\},', TABLE.read_text(), re.M)
    table = {}
    for name, expr in rows:
        bits = [b.strip() for b in expr.split("|")]
        assert name not in table, f"{name} has two rows"
        table[name] = set(MODES.values()) if bits == ["kAnyMode"] else {MODES[b] for b in bits}
    return table


CALL_MODES = read_table()


def test_the_table_has_a_row_for_each_fmi2_and_fmi3_function_that_takes_an_instance_and_is_supported():
    # A parse that found nothing (a reformatted table) must not pass as "every row checked".
    assert sum(n.startswith("fmi2") for n in CALL_MODES) >= 25
    assert sum(n.startswith("fmi3") for n in CALL_MODES) >= 40
    # Facts of the standards the table must keep.
    assert CALL_MODES["fmi2DoStep"] == CALL_MODES["fmi3DoStep"] == {"Step Mode"}
    assert "Instantiated" not in CALL_MODES["fmi2GetReal"]  # FMI 2: no get before enterInitializationMode
    assert "Instantiated" in CALL_MODES["fmi3GetFloat64"]  # FMI 3: parameters can be read at once
    assert CALL_MODES["fmi2SetupExperiment"] == {"Instantiated"}


P, S, D, I, B = c_void_p, c_size_t, c_double, c_int, c_bool
NUL = (P, None)


def arguments(function):
    """(ctype, value) of every argument after the instance: empty and harmless in any mode."""
    v = function[3]
    name = function[4:]
    boolean = I if v == "2" else B
    fixed = {
        "SetDebugLogging": [(boolean, 1), (S, 0), NUL],
        "SetupExperiment": [(I, 0), (D, 0.0), (D, 0.0), (I, 0), (D, 0.0)],
        "EnterInitializationMode": [] if v == "2" else [(B, False), (D, 0.0), (D, 0.0), (B, False), (D, 0.0)],
        "ExitInitializationMode": [], "Terminate": [], "Reset": [],
        "GetFMUstate": [NUL], "SetFMUstate": [NUL], "FreeFMUstate": [NUL],
        "GetFMUState": [NUL], "SetFMUState": [NUL], "FreeFMUState": [NUL],
        "SerializedFMUstateSize": [NUL, NUL], "SerializedFMUStateSize": [NUL, NUL],
        "SerializeFMUstate": [NUL, NUL, (S, 0)], "SerializeFMUState": [NUL, NUL, (S, 0)],
        "DeSerializeFMUstate": [NUL, (S, 0), NUL], "DeserializeFMUState": [NUL, (S, 0), NUL],
        "DoStep": [(D, 0.0), (D, 1e-3), (boolean, 0)] + ([] if v == "2" else [NUL] * 4),
        "GetBinary": [NUL, (S, 0), NUL, NUL, (S, 0)], "SetBinary": [NUL, (S, 0), NUL, NUL, (S, 0)],
        "GetClock": [NUL, (S, 0), NUL], "SetClock": [NUL, (S, 0), NUL],
    }
    if name in fixed:
        return fixed[name]
    if v == "2" and re.fullmatch(r"Get\w+Status|GetStatus", name):
        return [(I, 0), NUL]
    if re.fullmatch(r"[GS]et\w+", name):  # value references, their number, values (FMI 3: their number)
        return [NUL, (S, 0), NUL] + ([] if v == "2" else [(S, 0)])
    raise AssertionError(f"no arguments known for {function}: add them to arguments()")


class Binary:
    """One FMU binary called through ctypes, each instance with its log messages kept."""

    def __init__(self, path, version):
        self.version = version
        self.unzipdir = extract(str(path))
        md = read_model_description(str(path))
        self.token = md.guid.encode()
        platform = "linux64" if version == 2 else "x86_64-linux"
        so = Path(self.unzipdir) / "binaries" / platform / f"{md.coSimulation.modelIdentifier}.so"
        self.dll = ctypes.CDLL(str(so))
        self.logs = []  # (category, message) of the newest instance
        if version == 2:
            self.cb = fmi2CallbackFunctions()
            self.cb.logger = fmi2CallbackLoggerTYPE(lambda env, n, s, c, m: self.logs.append((c.decode(), m.decode())))
            self.cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(fmpy.calloc)
            self.cb.freeMemory = fmi2CallbackFreeMemoryTYPE(fmpy.free)
        else:
            self.log_message = fmi3LogMessageCallback(lambda env, s, c, m: self.logs.append((c.decode(), m.decode())))

    def call(self, function, instance, args=()):
        f = getattr(self.dll, function)
        f.restype = c_int
        f.argtypes = [P] + [a[0] for a in args]
        return f(instance, *[a[1] for a in args])

    def instantiate(self):
        self.logs = []
        if self.version == 2:
            f = self.dll.fmi2Instantiate
            f.restype = P
            f.argtypes = [c_char_p, c_int, c_char_p, c_char_p, POINTER(fmi2CallbackFunctions), c_int, c_int]
            inst = f(b"modes", 1, self.token, b"", byref(self.cb), 0, 0)
        else:
            f = self.dll.fmi3InstantiateCoSimulation
            f.restype = P
            f.argtypes = [c_char_p, c_char_p, c_char_p, B, B, B, B, P, S, P, fmi3LogMessageCallback, P]
            inst = f(b"modes", self.token, None, False, False, False, False, None, 0, None, self.log_message, None)
        assert inst, self.logs
        return inst

    def free(self, instance):
        f = getattr(self.dll, f"fmi{self.version}FreeInstance")
        f.restype, f.argtypes = None, [P]
        f(instance)

    def instance_in(self, mode):
        """A new instance driven into `mode` by calls that must succeed."""
        inst = self.instantiate()
        p = f"fmi{self.version}"
        steps = {
            "Instantiated": [],
            "Initialization Mode": ["EnterInitializationMode"],
            "Step Mode": ["EnterInitializationMode", "ExitInitializationMode"],
            "Terminated": ["EnterInitializationMode", "ExitInitializationMode", "Terminate"],
            "Error (after a failed call)": ["EnterInitializationMode", "ExitInitializationMode"],
        }[mode]
        for s in steps:
            assert self.call(p + s, inst, arguments(p + s)) == 0, self.logs
        if mode.startswith("Error"):  # a failed call: an unknown value reference
            vr, value = (c_uint32 * 1)(4_000_000_000), (c_double * 1)()
            get = "fmi2GetReal" if self.version == 2 else "fmi3GetFloat64"
            extra = [] if self.version == 2 else [(S, 1)]
            assert self.call(get, inst, [(P, ctypes.cast(vr, P)), (S, 1), (P, ctypes.cast(value, P))] + extra) == 3
            assert any("unknown value reference 4000000000" in m for _, m in self.logs), self.logs
        del self.logs[:]
        return inst


MODELS = dfmu.MODELS


@pytest.fixture(scope="module")
def binaries(tmp_path_factory):
    d = tmp_path_factory.mktemp("modes")
    return {(m, v): Binary(dfmu.export(d / f"{m}{v}.fmu", fmi_version=v, model=m), v)
            for m in MODELS for v in (2, 3)}


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("function", sorted(CALL_MODES))
def test_a_function_is_refused_with_a_logged_error_exactly_in_the_modes_its_row_does_not_list(binaries, model,
                                                                                                function):
    b = binaries[(model, int(function[3]))]
    refusal = re.compile(re.escape(function) + r": not allowed in (.*)$")
    for mode in MODES.values():
        inst = b.instance_in(mode)
        status = b.call(function, inst, arguments(function))
        refused = [m for c, m in b.logs if refusal.match(m)]
        errors = [m for c, m in b.logs if c == "logStatusError"]
        b.free(inst)
        if mode in CALL_MODES[function]:
            assert not refused, (mode, refused)
        else:
            assert status == 3, (mode, status, b.logs)
            assert refused == [f"{function}: not allowed in {mode}"], (mode, b.logs)
            assert errors == refused, (mode, errors)


def declared_functions(version):
    header = (Path(fmpy.__file__).parent / "c-code" / f"fmi{version}Functions.h").read_text()
    return set(re.findall(r"^\s*FMI%d_Export\s+\w+TYPE\s+(\w+);" % version, header, re.M))


# Functions without an instance to check, or that answer in every mode.
NO_INSTANCE = {"fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2Instantiate", "fmi2FreeInstance", "fmi3GetVersion",
               "fmi3InstantiateModelExchange", "fmi3InstantiateCoSimulation", "fmi3InstantiateScheduledExecution",
               "fmi3FreeInstance"}


@pytest.mark.parametrize("version", (2, 3))
def test_every_declared_function_outside_the_table_is_refused_as_not_supported_in_every_mode(binaries, version):
    declared = declared_functions(version)
    in_table = {f for f in CALL_MODES if f.startswith(f"fmi{version}")}
    assert in_table <= declared, in_table - declared
    rest = sorted(declared - in_table - NO_INSTANCE)
    assert rest  # Model Exchange and the like
    b = binaries[("DrillString", version)]
    for mode in MODES.values():
        for function in rest:
            inst = b.instance_in(mode)
            # Only the instance is passed: the functions read no other argument (x86-64 and AArch64 pass
            # the first arguments in registers, so the missing ones are never read from the stack).
            status = b.call(function, inst)
            messages = [m for c, m in b.logs if c == "logStatusError"]
            b.free(inst)
            assert status == 3 and len(messages) == 1 and messages[0].startswith(f"{function}: not supported: "), \
                (mode, function, b.logs)
