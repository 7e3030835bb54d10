// Bindings of the small variable tables of drillstring/table.hpp (controllers, WOB law, autodriller),
// written once: numbers from Python objects, a table as a list of dicts, parameters from and to
// {public name: value}, and the versioned state bytes of a core object.
#pragma once
#include <pybind11/pybind11.h>

#include <cstdint>
#include <string>

#include "drillstring/table.hpp"
#include "variable_dict.hpp"

namespace ds_bindings {

namespace py = pybind11;
using drillstring::TableVariable;
using drillstring::table_find;
using drillstring::table_get_parameter;
using drillstring::table_set_parameter;

inline double number(const py::handle& obj, const std::string& name) {
    if (py::isinstance<py::bool_>(obj))
        throw py::value_error(name + ": must be a number, got bool");
    try {
        return py::float_(py::reinterpret_borrow<py::object>(obj)).cast<double>();
    } catch (py::error_already_set&) {
        throw py::value_error(name + ": must be a number, got " + std::string(py::str(py::type::of(obj))));
    }
}

// A small table (drillstring/table.hpp) as a list of dicts (variable_dict.hpp).
template <class P>
py::list table_list(const TableVariable<P>* table, std::size_t count) {
    py::list out;
    for (std::size_t i = 0; i < count; ++i)
        out.append(variable_dict(table[i], table[i].causality_name(), table[i].type_name()));
    return out;
}

// Parameters from {public name: value}, each value checked at the set, the combination by validate();
// `what` names the model in the message for an unknown name ("controller", "WOB law").
template <class P>
P table_parameters_from(const py::dict& d, const TableVariable<P>* table, std::size_t count, const char* what) {
    using Causality = typename TableVariable<P>::Causality;
    P p;
    for (auto item : d) {
        const std::string name = py::str(item.first);
        const TableVariable<P>* v = table_find(table, count, name);
        if (!v || v->causality != Causality::Parameter) {
            std::string known;
            for (std::size_t i = 0; i < count; ++i)
                if (table[i].causality == Causality::Parameter)
                    known += std::string(known.empty() ? "" : ", ") + table[i].name;
            throw py::value_error(std::string("unknown ") + what + " parameter '" + name + "' (known: " + known + ")");
        }
        table_set_parameter(p, *v, number(item.second, name));
    }
    validate(p);  // found by argument-dependent lookup in namespace drillstring
    return p;
}

// {public name: value} of every parameter (Integer ones as int).
template <class P>
py::dict table_parameters_dict(const P& p, const TableVariable<P>* table, std::size_t count) {
    py::dict d;
    for (std::size_t i = 0; i < count; ++i) {
        const TableVariable<P>& v = table[i];
        if (v.causality != TableVariable<P>::Causality::Parameter) continue;
        if (v.integer) d[v.name] = p.*(v.integer_parameter);
        else d[v.name] = table_get_parameter(p, v);
    }
    return d;
}

// serialize_state() → bytes and deserialize_state(bytes) of a core object (Controller, WobLaw) whose state
// the core writes as versioned bytes (serialize(state); `deserialize` reads them back).
template <class T, class State>
void def_state_bytes(py::class_<T>& cls, State (*deserialize)(const std::uint8_t*, std::size_t)) {
    cls.def("serialize_state",
            [](const T& x) {
                const auto b = serialize(x.state());
                return py::bytes(reinterpret_cast<const char*>(b.data()), b.size());
            })
        .def(
            "deserialize_state",
            [deserialize](T& x, const py::bytes& data) {
                const std::string s = data;
                x.set_state(deserialize(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()));
            },
            py::arg("data"));
}

}  // namespace ds_bindings
