// drillstring._core: bindings of the top-drive controllers (cpp/include/drillstring/controllers.hpp) and
// of the WOB law (cpp/include/drillstring/wob_law.hpp, the WobController FMU's table and law).
// Registered from module.cpp by one call, ds_register_controllers(m). Parameters are passed by their
// public names ("controller.kp", ...); core errors become ValueError.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <complex>
#include <limits>
#include <string>

#include "drillstring/controllers.hpp"
#include "drillstring/errors.hpp"
#include "drillstring/wob_law.hpp"
#include "table_bindings.hpp"

namespace py = pybind11;
using namespace drillstring;
using namespace ds_bindings;

namespace {

ControllerParameters parameters_from(const py::dict& d) {
    return table_parameters_from(d, controller_variables(), controller_variable_count(), "controller");
}

WobLawParameters wob_parameters_from(const py::dict& d) {
    return table_parameters_from(d, wob_variables(), wob_variable_count(), "WOB law");
}

struct PyControllerState {
    ControllerState state;
};

}  // namespace

void ds_register_controllers(py::module_& m) {
    m.def("controller_variables", []() { return table_list(controller_variables(), controller_variable_count()); });

    py::class_<PyControllerState>(m, "ControllerState", "A copy of a controller's full state.")
        .def("__eq__", [](const PyControllerState& a, const PyControllerState& b) { return a.state == b.state; })
        .def("__copy__", [](const PyControllerState& s) { return s; })
        .def("__deepcopy__", [](const PyControllerState& s, py::dict) { return s; })
        .def_property_readonly("samples", [](const PyControllerState& s) { return s.state.samples; })
        .def_property_readonly("output", [](const PyControllerState& s) { return s.state.output; })
        .def_property_readonly("integral", [](const PyControllerState& s) { return s.state.integral; });

    py::class_<Controller> controller(m, "Controller",
                                      "A discrete-time top-drive controller (0 stiff PI, 1 SoftTorque, 2 ZTorque) "
                                      "with a zero-order hold on its motor torque.");
    controller
        .def(py::init([](const py::dict& d) { return Controller(parameters_from(d)); }), py::arg("parameters"))
        .def(
            "step",
            [](Controller& c, double t, double sp, double w, double tau) { return c.step(t, sp, w, tau); },
            py::arg("t"), py::arg("setpoint_speed"), py::arg("measured_speed"), py::arg("measured_torque"))
        .def_property_readonly("output", &Controller::output)
        .def_property_readonly("speed_command", [](const Controller& c) { return c.state().speed_command; })
        .def_property_readonly("torque_filtered", [](const Controller& c) { return c.state().torque_filtered; })
        .def_property_readonly("samples", [](const Controller& c) { return c.state().samples; })
        .def_property_readonly("saturated", [](const Controller& c) { return c.state().saturated; })
        .def("reset", &Controller::reset)
        .def("parameters",
             [](const Controller& c) {
                 return table_parameters_dict(c.parameters(), controller_variables(), controller_variable_count());
             })
        .def("tuning",
             [](const Controller& c) {
                 const ControllerTuning& t = c.tuning();
                 py::dict d;
                 d["kp"] = t.kp;
                 d["ki"] = t.ki;
                 d["lowpass_coefficient"] = t.lp_a;
                 d["highpass_coefficient"] = t.hp_b;
                 d["delay_samples"] = t.delay_samples;
                 return d;
             })
        .def("get_state", [](const Controller& c) { return PyControllerState{c.state()}; })
        .def("set_state", [](Controller& c, const PyControllerState& s) { c.set_state(s.state); }, py::arg("state"))
        .def(
            "impedance",
            [](const Controller& c, py::array_t<double, py::array::c_style | py::array::forcecast> omega,
               bool continuous) {
                py::array_t<std::complex<double>> out(omega.request().shape);
                const double* w = omega.data();
                std::complex<double>* o = out.mutable_data();
                for (py::ssize_t i = 0; i < omega.size(); ++i) o[i] = c.impedance(w[i], continuous);
                return out;
            },
            py::arg("omega"), py::arg("continuous") = false)
        .def(
            "reflectivity",
            [](const Controller& c, py::array_t<double, py::array::c_style | py::array::forcecast> omega,
               bool continuous) {
                py::array_t<double> out(omega.request().shape);
                const double* w = omega.data();
                double* o = out.mutable_data();
                for (py::ssize_t i = 0; i < omega.size(); ++i) o[i] = c.reflectivity(w[i], continuous);
                return out;
            },
            py::arg("omega"), py::arg("continuous") = false);
    def_state_bytes(controller, deserialize_controller_state);

    // --- the WOB law (seed 002), the WobController FMU's table
    m.def("wob_variables", []() { return table_list(wob_variables(), wob_variable_count()); });

    py::class_<WobLaw> wob(m, "WobLaw",
                           "The WOB law W = wob.gain |omega| + wob.floor, sampled every wob.period (0: every step) "
                           "on the grid start_time + n period and held; 0 before the first sample.");
    wob.def(py::init([](const py::dict& d, double start_time) { return WobLaw(wob_parameters_from(d), start_time); }),
            py::arg("parameters"), py::arg("start_time") = 0.0)
        .def("weight", &WobLaw::weight, py::arg("bit_speed"))
        .def("step", &WobLaw::step, py::arg("t"), py::arg("measured_bit_speed"))
        .def_property_readonly("output", &WobLaw::output)
        .def_property_readonly("samples", [](const WobLaw& w) { return w.state().samples; })
        .def("reset", &WobLaw::reset, py::arg("start_time") = 0.0)
        .def("parameters",
             [](const WobLaw& w) { return table_parameters_dict(w.parameters(), wob_variables(), wob_variable_count()); });
    def_state_bytes(wob, deserialize_wob_law_state);
}
