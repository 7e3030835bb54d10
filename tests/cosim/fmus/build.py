"""Builds the co-simulation test FMUs from the C sources next to this file: their model descriptions are
written here, the sources are compiled with the system C compiler against the FMI headers that ship
with fmpy (``fmpy/c-code``), and every FMI function a source does not define gets a stub returning an
error (fmpy loads them all), generated from the headers' function types.

``build(kind, directory)`` returns the path of one FMU; ``KINDS`` lists what can be built.
``build_python(directory)`` builds the pythonfmu3 FMU of TypedPython.py.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import uuid
import zipfile
from pathlib import Path
from typing import Dict, List, NamedTuple, Optional, Sequence, Tuple
from xml.sax.saxutils import quoteattr

import fmpy

HERE = Path(__file__).resolve().parent
HEADERS = Path(fmpy.__file__).resolve().parent / "c-code"
ENUM_ITEMS = (("low", 1), ("mid", 2), ("high", 3))


class Var(NamedTuple):
    name: str
    type: str
    vr: int
    causality: str
    start: Optional[str] = None
    dims: Tuple[str, ...] = ()  # "3" (fixed) or "vr:40" (a structural parameter)


def _io(prefix: str, type_: str, vr: int, start: str) -> List[Var]:
    return [Var(f"{prefix}_in", type_, vr, "input", start), Var(f"{prefix}_out", type_, vr + 1, "output")]


TYPES2 = [
    Var("r_in", "Real", 1, "input", "0"), Var("r_out", "Real", 2, "output"),
    Var("terminate_at", "Real", 3, "parameter", "1e300"), Var("max_step", "Real", 4, "parameter", "1e300"),
    Var("gain", "Real", 5, "parameter", "2"),
    *_io("i", "Integer", 10, "0"), *_io("b", "Boolean", 20, "false"), *_io("s", "String", 30, "start"),
    Var("e_in", "Enumeration", 40, "input", "1"), Var("e_out", "Enumeration", 41, "output"),
]

TYPES3 = [
    Var("time", "Float64", 0, "independent"),
    *_io("f64", "Float64", 1, "0"),
    Var("terminate_at", "Float64", 3, "parameter", "1e300"), Var("gain", "Float64", 4, "parameter", "2"),
    Var("return_early_at", "Float64", 8, "parameter", "1e300"),
    Var("arr_in", "Float64", 5, "input", "0 0 0", ("3",)), Var("arr_out", "Float64", 6, "output", None, ("2", "3")),
    Var("n", "UInt64", 40, "structuralParameter", "3"), Var("y", "Float64", 7, "output", None, ("vr:40",)),
    *_io("f32", "Float32", 10, "0"), *_io("i8", "Int8", 12, "0"), *_io("u8", "UInt8", 14, "0"),
    *_io("i16", "Int16", 16, "0"), *_io("u16", "UInt16", 18, "0"), *_io("i32", "Int32", 20, "0"),
    *_io("u32", "UInt32", 22, "0"), *_io("i64", "Int64", 24, "0"), *_io("u64", "UInt64", 26, "0"),
    *_io("bool", "Boolean", 28, "false"), *_io("str", "String", 30, "start"), *_io("bin", "Binary", 32, ""),
    Var("enum_in", "Enumeration", 34, "input", "1"), Var("enum_out", "Enumeration", 35, "output"),
]

CONTROLLER3 = [
    Var("time", "Float64", 0, "independent"),
    Var("measured.speed", "Float64", 1, "input", "0"), Var("setpoint.speed", "Float64", 2, "input", "0"),
    Var("kp", "Float64", 3, "parameter", "1"), Var("ki", "Float64", 4, "parameter", "0"),
    Var("enable", "Boolean", 5, "input", "false"), Var("mode", "Int32", 6, "input", "0"),
    Var("motor_torque", "Float32", 7, "output"),
]


class Kind(NamedTuple):
    source: Optional[str]  # None: a model description only (refused before any binary is loaded)
    version: int
    variables: Sequence[Var]
    variable_step: bool = True
    extra: str = ""  # "needsExecutionTool", "modelExchangeOnly", "scheduledExecution"


KINDS: Dict[str, Kind] = {
    "types2": Kind("types2.c", 2, TYPES2),
    "types2_fixed_step": Kind("types2.c", 2, TYPES2, variable_step=False),
    "types3": Kind("types3.c", 3, TYPES3),
    "types3_fixed_step": Kind("types3.c", 3, TYPES3, variable_step=False),
    "controller3": Kind("controller3.c", 3, CONTROLLER3),
    "needs_tool2": Kind(None, 2, TYPES2, extra="needsExecutionTool"),
    "model_exchange2": Kind(None, 2, TYPES2, extra="modelExchangeOnly"),
    "scheduled3": Kind(None, 3, CONTROLLER3, extra="scheduledExecution"),
}


def _variability(v: Var) -> str:
    if v.causality in ("parameter", "structuralParameter"):
        return "fixed"
    return "continuous" if v.type in ("Real", "Float32", "Float64") else "discrete"


def _fmi2_xml(model: str, kind: Kind) -> str:
    vs = kind.variables
    out = ['<?xml version="1.0" encoding="UTF-8"?>\n',
           f'<fmiModelDescription fmiVersion="2.0" modelName="{model}" guid="{{{uuid.uuid4()}}}" '
           'generationTool="drillstring tests" variableNamingConvention="flat" numberOfEventIndicators="0">\n']
    if kind.extra == "modelExchangeOnly":
        out.append(f'  <ModelExchange modelIdentifier="{model}"/>\n')
    else:
        tool = ' needsExecutionTool="true"' if kind.extra == "needsExecutionTool" else ""
        out.append(f'  <CoSimulation modelIdentifier="{model}"{tool} canHandleVariableCommunicationStepSize='
                   f'"{str(kind.variable_step).lower()}"/>\n')
    out.append('  <TypeDefinitions><SimpleType name="Level"><Enumeration>'
               + "".join(f'<Item name="{n}" value="{x}"/>' for n, x in ENUM_ITEMS)
               + '</Enumeration></SimpleType></TypeDefinitions>\n')
    out.append('  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>\n  <ModelVariables>\n')
    for v in vs:
        start = f" start={quoteattr(v.start)}" if v.start is not None else ""
        declared = ' declaredType="Level"' if v.type == "Enumeration" else ""
        out.append(f'    <ScalarVariable name={quoteattr(v.name)} valueReference="{v.vr}" causality="{v.causality}" '
                   f'variability="{_variability(v)}"><{v.type}{declared}{start}/></ScalarVariable>\n')
    outputs = [i + 1 for i, v in enumerate(vs) if v.causality == "output"]
    out.append('  </ModelVariables>\n  <ModelStructure>\n    <Outputs>'
               + "".join(f'<Unknown index="{i}"/>' for i in outputs) + '</Outputs>\n    <InitialUnknowns>'
               + "".join(f'<Unknown index="{i}"/>' for i in outputs) + '</InitialUnknowns>\n'
               '  </ModelStructure>\n</fmiModelDescription>\n')
    return "".join(out)


def _fmi3_xml(model: str, kind: Kind) -> str:
    vs = kind.variables
    out = ['<?xml version="1.0" encoding="UTF-8"?>\n',
           f'<fmiModelDescription fmiVersion="3.0" modelName="{model}" instantiationToken="{{{uuid.uuid4()}}}" '
           'generationTool="drillstring tests" variableNamingConvention="flat">\n']
    if kind.extra == "scheduledExecution":
        out.append(f'  <ScheduledExecution modelIdentifier="{model}"/>\n')
    else:
        out.append(f'  <CoSimulation modelIdentifier="{model}" canHandleVariableCommunicationStepSize='
                   f'"{str(kind.variable_step).lower()}"/>\n')
    out.append('  <TypeDefinitions><EnumerationType name="Level">'
               + "".join(f'<Item name="{n}" value="{x}"/>' for n, x in ENUM_ITEMS)
               + '</EnumerationType></TypeDefinitions>\n')
    out.append('  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>\n  <ModelVariables>\n')
    for v in vs:
        attrs = f'name={quoteattr(v.name)} valueReference="{v.vr}" causality="{v.causality}"'
        if v.causality != "independent":
            attrs += f' variability="{_variability(v)}"'
        if v.type == "Enumeration":
            attrs += ' declaredType="Level"'
        inner = ""
        if v.start is not None:
            if v.type in ("String", "Binary"):
                inner += f"<Start value={quoteattr(v.start)}/>"
            else:
                attrs += f" start={quoteattr(v.start)}"
        for d in v.dims:
            inner += f'<Dimension valueReference="{d[3:]}"/>' if d.startswith("vr:") else f'<Dimension start="{d}"/>'
        out.append(f"    <{v.type} {attrs}>{inner}</{v.type}>\n" if inner else f"    <{v.type} {attrs}/>\n")
    outputs = [v.vr for v in vs if v.causality == "output"]
    out.append('  </ModelVariables>\n  <ModelStructure>\n'
               + "".join(f'    <Output valueReference="{r}"/>\n' for r in outputs)
               + "".join(f'    <InitialUnknown valueReference="{r}"/>\n' for r in outputs)
               + '  </ModelStructure>\n</fmiModelDescription>\n')
    return "".join(out)


_TYPEDEF = re.compile(r"typedef\s+([\w\s\*]+?)\s*\b(fmi[23]\w+)TYPE\s*\(([^;]*?)\)\s*;", re.S)
_TYPE_WORDS = {"const", "size_t", "int", "char", "void", "unsigned", "*"}


def _named(param: str, i: int) -> str:
    """A parameter of a header's function type with a name (FMI 2's headers leave them out)."""
    param = " ".join(param.split())
    if param in ("void", ""):
        return param
    array = param.endswith("[]")
    base = param[:-2].rstrip() if array else param
    last = base.replace("*", " * ").split()[-1]
    if last in _TYPE_WORDS or re.match(r"fmi[23][A-Z]", last) or len(base.replace("*", " ").split()) == 1:
        base = f"{base} p{i}"
    return base + ("[]" if array else "")


def _stubs(version: int, defined: Sequence[str]) -> str:
    """C definitions, returning an error, of every function in the FMI headers not in ``defined``."""
    text = (HEADERS / f"fmi{version}FunctionTypes.h").read_text()
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    out = [f'#include "fmi{version}Functions.h"\n']
    for ret, name, params in _TYPEDEF.findall(text):
        if name in defined:
            continue
        args = ", ".join(_named(p, i) for i, p in enumerate(params.split(",")))
        ret = " ".join(ret.split())
        body = ("return NULL;" if ret in ("fmi2Component", "fmi3Instance") else
                "return \"stub\";" if "char" in ret else "" if ret == "void" else f"return fmi{version}Error;")
        out.append(f"{ret} {name}({args}) {{ {body} }}\n")
    return "".join(out)


def build(kind_name: str, directory: Path) -> Path:
    """Builds FMU ``kind_name`` (a key of :data:`KINDS`) in ``directory``; returns its path."""
    kind = KINDS[kind_name]
    work = Path(directory) / kind_name
    if work.exists():
        shutil.rmtree(work)
    work.mkdir(parents=True)
    xml = _fmi2_xml(kind_name, kind) if kind.version == 2 else _fmi3_xml(kind_name, kind)
    (work / "modelDescription.xml").write_text(xml)
    files = [work / "modelDescription.xml"]
    if kind.source is not None:
        cc = shutil.which("cc") or shutil.which("gcc")
        assert cc, "the test FMUs need a C compiler (cc or gcc) on PATH"
        src = HERE / kind.source
        obj = work / "model.o"
        subprocess.run([cc, "-c", "-fPIC", "-O1", "-Wall", f"-I{HEADERS}", str(src), "-o", str(obj)], check=True)
        symbols = subprocess.run(["nm", "-g", "--defined-only", str(obj)], check=True, capture_output=True,
                                 text=True).stdout
        defined = [line.split()[-1] for line in symbols.splitlines() if line.strip()]
        (work / "stubs.c").write_text(_stubs(kind.version, defined))
        platform = fmpy.platform if kind.version == 2 else fmpy.platform_tuple
        lib = work / "binaries" / platform / f"{kind_name}{fmpy.sharedLibraryExtension}"
        lib.parent.mkdir(parents=True)
        subprocess.run([cc, "-shared", "-fPIC", "-O1", f"-I{HEADERS}", str(obj), str(work / "stubs.c"),
                        "-o", str(lib)], check=True)
        files.append(lib)
    fmu = Path(directory) / f"{kind_name}.fmu"
    with zipfile.ZipFile(fmu, "w") as z:
        for f in files:
            z.write(f, f.relative_to(work).as_posix())
    return fmu


def build_python(directory: Path) -> Path:
    """The pythonfmu3 FMU of TypedPython.py, built in ``directory``."""
    from pythonfmu3 import FmuBuilder

    return Path(FmuBuilder.build_FMU(HERE / "TypedPython.py", dest=Path(directory)))
