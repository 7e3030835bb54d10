// drillstring._core: bindings of the autodriller (cpp/include/drillstring/autodriller.hpp, the AutoDriller
// FMU's table and controller). Registered from module.cpp by one call, ds_register_autodriller(m).
// Parameters are passed by their public names ("autodriller.wob_kp", ...); core errors become ValueError.
#include <pybind11/pybind11.h>

#include <string>

#include "drillstring/autodriller.hpp"
#include "drillstring/errors.hpp"
#include "table_bindings.hpp"

namespace py = pybind11;
using namespace drillstring;
using namespace ds_bindings;

void ds_register_autodriller(py::module_& m) {
    m.def("autodriller_variables", []() { return table_list(autodriller_variables(), autodriller_variable_count()); });

    py::class_<AutoDriller> cls(
        m, "AutoDriller",
        "The autodriller: block velocity from WOB or ROP control with a surface-torque limiter (the most "
        "restrictive loop wins), sampled every autodriller.sample_period on the grid start_time + n period and "
        "held; 0 before the first sample.");
    cls.def(py::init([](const py::dict& d, double start_time) {
                return AutoDriller(table_parameters_from(d, autodriller_variables(), autodriller_variable_count(),
                                                         "autodriller"),
                                   start_time);
            }),
            py::arg("parameters"), py::arg("start_time") = 0.0)
        .def(
            "step",
            [](AutoDriller& a, double t, double wob_sp, double rop_sp, double hook_load, double torque,
               double bit_depth, double weight_on_bit) {
                return a.step(t, AutoDrillerInputs{wob_sp, rop_sp, hook_load, torque, bit_depth, weight_on_bit});
            },
            py::arg("t"), py::arg("setpoint_weight_on_bit"), py::arg("setpoint_rate_of_penetration"),
            py::arg("measured_hook_load"), py::arg("measured_torque"), py::arg("measured_bit_depth"),
            py::arg("measured_weight_on_bit") = 0.0)
        .def_property_readonly("output", &AutoDriller::output)
        .def("outputs",
             [](const AutoDriller& a) {
                 py::dict d;
                 for (std::size_t i = 0; i < autodriller_variable_count(); ++i) {
                     const AutoDrillerVariable& v = autodriller_variables()[i];
                     if (v.causality != AutoDrillerCausality::Output) continue;
                     const double x = autodriller_output(&a, v);
                     if (v.integer) d[v.name] = static_cast<int>(x);
                     else d[v.name] = x;
                 }
                 return d;
             })
        .def_property_readonly("samples", [](const AutoDriller& a) { return a.state().samples; })
        .def_property_readonly("off_bottom_hook_load",
                               [](const AutoDriller& a) { return a.state().off_bottom_hook_load; })
        .def("reset", &AutoDriller::reset, py::arg("start_time") = 0.0)
        .def("parameters", [](const AutoDriller& a) {
            return table_parameters_dict(a.parameters(), autodriller_variables(), autodriller_variable_count());
        });
    def_state_bytes(cls, deserialize_autodriller_state);
}
