"""A pythonfmu3 FMU for the master's tests (built by tests/cosim/fmus/build.py: build_python): the FMI 3
types pythonfmu3 offers as inputs and outputs.

    total (Int64) += count (Int32) at each step while enable (Boolean) is true
    disabled (Boolean) = not enable       label_out (String) = label       level (Float64) = 0.5 * total
"""

from pythonfmu3 import Boolean, Fmi3Causality, Fmi3Slave, Fmi3Variability, Float64, Int32, Int64, String


class TypedPython(Fmi3Slave):
    author = "drillstring tests"
    description = "Boolean, Int32, Int64, Float64 and String inputs and outputs"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.time = 0.0
        self.enable, self.count, self.label = False, 1, "start"
        self.total, self.disabled, self.label_out, self.level = 0, True, "start", 0.0
        inp = dict(causality=Fmi3Causality.input, variability=Fmi3Variability.discrete)
        out = dict(causality=Fmi3Causality.output, variability=Fmi3Variability.discrete)
        self.register_variable(Float64("time", causality=Fmi3Causality.independent,
                                       variability=Fmi3Variability.continuous))
        self.register_variable(Boolean("enable", start=False, **inp))
        self.register_variable(Int32("count", start=1, **inp))
        self.register_variable(String("label", start="start", **inp))
        self.register_variable(Int64("total", **out))
        self.register_variable(Boolean("disabled", **out))
        self.register_variable(String("label_out", **out))
        self.register_variable(Float64("level", causality=Fmi3Causality.output,
                                       variability=Fmi3Variability.continuous))

    def do_step(self, current_time, step_size):
        if self.enable:
            self.total += self.count
        self.disabled = not self.enable
        self.label_out = self.label
        self.level = 0.5 * self.total
        self.time = current_time + step_size
        return True
