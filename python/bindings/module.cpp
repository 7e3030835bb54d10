// drillstring._core: thin pybind11 bindings over the simulator facade (cpp/include/drillstring).
// Names come from the variable table; core errors (ParameterError, StateError) become ValueError.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>

#include "drillstring/boundary.hpp"
#include "drillstring/case_keys.hpp"
#include "drillstring/cpu_features.hpp"
#include "drillstring/errors.hpp"
#include "drillstring/modes.hpp"
#include "drillstring/quantity.hpp"
#include "drillstring/run.hpp"
#include "drillstring/simulator.hpp"
#include "drillstring/variables.hpp"
#include "conversions.hpp"
#include "variable_dict.hpp"
#include "well_dict.hpp"

namespace py = pybind11;
using namespace drillstring;
using ds_bindings::to_array;
using ds_bindings::to_number;

namespace {

std::vector<double> to_vector(const py::handle& obj, const std::string& name) {
    try {
        auto arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
        if (!arr) throw py::value_error(name + ": must be a sequence of numbers");
        if (arr.ndim() > 1) throw py::value_error(name + ": must be one-dimensional");
        return std::vector<double>(arr.data(), arr.data() + arr.size());
    } catch (py::error_already_set&) {
        throw py::value_error(name + ": must be a sequence of numbers");
    }
}


const VariableInfo& lookup(const std::string& name) {
    const VariableInfo* v = find_variable(name);
    if (!v) throw py::value_error("unknown variable '" + name + "'");
    return *v;
}

Section section_from_dict(const py::dict& d, std::size_t index, const Parameters& base) {
    Section s;
    s.name = "section" + std::to_string(index);
    s.density = base.material_density;
    s.shear_modulus = base.material_shear_modulus;
    const std::string prefix = "sections[" + std::to_string(index) + "]";
    for (auto item : d) {
        const std::string key = py::str(item.first);
        if (key == "name") {
            s.name = py::str(item.second);
            continue;
        }
        const double x = to_number(item.second, prefix + "." + key);
        if (key == "length") s.length = x;
        else if (key == "outer_diameter") s.outer_diameter = x;
        else if (key == "inner_diameter") s.inner_diameter = x;
        else if (key == "density") s.density = x;
        else if (key == "shear_modulus") s.shear_modulus = x;
        else if (key == "youngs_modulus") s.youngs_modulus = x;
        else if (key == "linear_mass") s.linear_mass = x;
        else if (key == "contact_diameter") s.contact_diameter = x;
        else
            throw py::value_error(prefix + ": unknown key '" + key +
                                  "' (allowed: " + case_key_list(kSectionKeys) + ")");
    }
    return s;
}

Parameters parameters_from(const py::dict& params, const py::object& sections, const py::object& profile,
                           const py::object& well = py::none()) {
    Parameters p;
    for (auto item : params) {
        const std::string name = py::str(item.first);
        const VariableInfo* v = find_variable(name);
        if (!v) throw py::value_error("unknown parameter '" + name + "'");
        if (v->causality != Causality::Parameter)
            throw py::value_error("'" + name + "' is an " + to_string(v->causality) + ", not a parameter");
        set_parameter(p, *v, to_number(item.second, name));
    }
    if (!sections.is_none()) {
        if (!py::isinstance<py::iterable>(sections) || py::isinstance<py::str>(sections) || py::isinstance<py::dict>(sections))
            throw py::value_error("sections: must be a sequence of dicts (one per section), got " +
                                  std::string(py::str(py::type::of(sections))));
        std::size_t i = 0;
        for (auto item : sections) {
            if (!py::isinstance<py::dict>(item)) throw py::value_error("sections: each section must be a dict");
            p.sections.push_back(section_from_dict(py::reinterpret_borrow<py::dict>(item), i++, p));
        }
        if (p.sections.empty()) throw py::value_error("sections: must not be empty when given");
    }
    if (!profile.is_none()) {
        if (!py::isinstance<py::dict>(profile))
            throw py::value_error("side_friction_profile: must be a dict with depth, static and dynamic, got " +
                                  std::string(py::str(py::type::of(profile))));
        auto d = py::reinterpret_borrow<py::dict>(profile);
        for (auto item : d) {
            const std::string key = py::str(item.first);
            if (key != "depth" && key != "static" && key != "dynamic")
                throw py::value_error("side_friction_profile: unknown key '" + key + "' (allowed: " +
                                      case_key_list(kFrictionProfileKeys) + ")");
        }
        for (const char* key : {"depth", "static", "dynamic"})
            if (!d.contains(key))
                throw py::value_error(std::string("side_friction_profile: missing '") + key + "'");
        p.side_friction_profile.depth = to_vector(d["depth"], "side_friction_profile.depth");
        p.side_friction_profile.static_torque = to_vector(d["static"], "side_friction_profile.static");
        p.side_friction_profile.dynamic_torque = to_vector(d["dynamic"], "side_friction_profile.dynamic");
        if (p.side_friction_profile.depth.empty()) throw py::value_error("side_friction_profile: must not be empty");
    }
    p.well = ds_bindings::well_from_dict(well);
    validate(p);
    return p;
}

py::dict section_dict(const Section& s) {
    py::dict d;
    d["name"] = s.name;
    d["length"] = s.length;
    d["outer_diameter"] = s.outer_diameter;
    d["inner_diameter"] = s.inner_diameter;
    d["density"] = s.density;
    d["shear_modulus"] = s.shear_modulus;
    d["youngs_modulus"] = s.youngs_modulus;
    d["linear_mass"] = s.linear_mass;
    d["contact_diameter"] = s.contact_diameter;
    d["polar_moment"] = s.polar_moment();
    d["wave_speed"] = s.wave_speed();
    d["impedance"] = s.impedance();
    d["travel_time"] = s.travel_time();
    return d;
}

py::dict profile_dict(const Profile& p) {
    py::dict d;
    d["depth"] = to_array(p.depth);
    d["speed"] = to_array(p.speed);
    d["torque"] = to_array(p.torque);
    return d;
}

struct PyState {
    State state;
    std::uint64_t grid_key;
};

// The work and memory limits are the core's (limits.hpp, docs/python-api.md "Limits"). A run's recorded
// samples (every input and output per sample) must fit in this many bytes.
constexpr double kMaxResultBytes = 4.0 * (1ull << 30);
// Ctrl-C is looked at after about this many cell updates (a fraction of a second).
constexpr double kCellUpdatesPerSignalCheck = 2e7;

std::string g(double x) {
    std::ostringstream os;
    os.precision(3);
    os << x;
    return os.str();
}

// Whether the interpreter has a pending signal (Ctrl-C): checked with the GIL, raised as its exception.
void check_signals() {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
}

// sim.step(n) in parts, looking at Ctrl-C between them: an interrupt leaves the simulator after a whole
// step (a consistent state) and raises KeyboardInterrupt. Called without the GIL.
void step_interruptibly(Simulator& sim, std::int64_t n) {
    const double cells = static_cast<double>(std::max<std::size_t>(sim.grid().segments, 1));
    const auto chunk = static_cast<std::int64_t>(std::max(1.0, kCellUpdatesPerSignalCheck / cells));
    while (n > 0) {
        const std::int64_t k = std::min(n, chunk);
        sim.step(k);
        n -= k;
        if (n > 0) check_signals();
    }
}

class Core {
public:
    Core(const py::dict& params, const py::object& sections, const py::object& profile, double start_time,
         const py::object& well)
        : sim_(parameters_from(params, sections, profile, well), start_time) {}

    // One method at a time uses the simulator (the thread model of docs/python-api.md): a call from another
    // thread waits, without the GIL, until the running one is done; a call from the thread already inside
    // (a progress callback calling back into its own Simulator) is refused with RuntimeError.
    class Use {
    public:
        explicit Use(const Core& c) : c_(c) {
            if (c.owner_.load() == std::this_thread::get_id())
                throw std::runtime_error(
                    "this Simulator is busy in this thread (a progress callback cannot use the simulator it reports "
                    "on)");
            if (!c.mutex_.try_lock()) {
                py::gil_scoped_release release;
                c.mutex_.lock();
            }
            c.owner_.store(std::this_thread::get_id());
        }
        ~Use() {
            c_.owner_.store(std::thread::id());
            c_.mutex_.unlock();
        }
        Use(const Use&) = delete;
        Use& operator=(const Use&) = delete;

    private:
        const Core& c_;
    };

    void step(long long n) {
        if (n < 0) throw py::value_error("n: must be >= 0");
        Use use(*this);
        sim_.check_work("step(n)", static_cast<double>(n));
        py::gil_scoped_release release;
        step_interruptibly(sim_, n);
    }

    // Simulator::advance_to's rule (the last step at or before t), with the work checked before it starts.
    std::int64_t advance_to(double t) {
        if (!std::isfinite(t)) throw py::value_error("t: must be finite, got " + g(t));
        Use use(*this);
        const std::int64_t n = sim_.steps_to(t);
        if (n == 0) return 0;
        py::gil_scoped_release release;
        step_interruptibly(sim_, n);
        return n;
    }

    void reset(double t0) {
        Use use(*this);
        sim_.reset(t0);
    }
    double dt() const {
        Use use(*this);
        return sim_.dt();
    }
    double time() const {
        Use use(*this);
        return sim_.time();
    }
    std::int64_t step_count() const {
        Use use(*this);
        return sim_.step_count();
    }
    py::dict profile() const {
        Use use(*this);
        return profile_dict(sim_.profile());
    }

    void set_input(const std::string& name, const py::handle& value) {
        Use use(*this);
        const VariableInfo& v = lookup(name);
        if (v.causality != Causality::Input) throw py::value_error("'" + name + "' is not an input");
        Inputs in = sim_.inputs();
        set_input_value(in, v, to_number(value, name));
        sim_.set_inputs(in);
    }
    static void set_input_value(Inputs& in, const VariableInfo& v, double x) { drillstring::set_input(in, v, x); }

    double get(const std::string& name) const {
        Use use(*this);
        const VariableInfo& v = lookup(name);
        switch (v.causality) {
            case Causality::Input: return get_input(sim_.inputs(), v);
            case Causality::Output: return get_output(sim_.outputs(), v);
            default: return get_parameter(sim_.parameters(), v);
        }
    }

    py::dict outputs() const {
        Use use(*this);
        const Outputs o = sim_.outputs();
        py::dict d;
        for (std::size_t i = 0; i < variable_count(); ++i) {
            const VariableInfo& v = variable_table()[i];
            if (v.causality == Causality::Output) d[v.name] = get_output(o, v);
        }
        return d;
    }

    py::dict parameters() const {
        Use use(*this);
        py::dict d;
        for (std::size_t i = 0; i < variable_count(); ++i) {
            const VariableInfo& v = variable_table()[i];
            if (v.causality == Causality::Parameter) {
                const double x = get_parameter(sim_.parameters(), v);
                if (v.type == VarType::Integer) d[v.name] = static_cast<int>(x); else d[v.name] = x;
            }
        }
        return d;
    }

    py::dict grid() const {
        Use use(*this);
        const Grid& g = sim_.grid();
        py::dict d;
        d["dt"] = g.dt;
        d["segments"] = g.segments;
        d["depth"] = to_array(g.node_depth);
        d["node_static_capacity"] = to_array(g.node_static);
        d["node_dynamic_torque"] = to_array(g.node_dynamic);
        d["segment_impedance"] = to_array(g.seg_impedance);
        py::list secs;
        const auto sections = sim_.parameters().effective_sections();
        std::size_t k = 0;
        for (const Section& s : sections) {
            if (s.length <= 0.0) continue;
            py::dict sd = section_dict(s);
            const SectionSpan& span = g.sections[k++];
            sd["first_segment"] = span.first_segment;
            sd["cells"] = span.cells;
            sd["cell_length"] = span.cell_length;
            sd["grid_travel_time"] = span.grid_travel_time;
            secs.append(sd);
        }
        d["sections"] = secs;
        d["total_static_capacity"] = g.total_static_capacity();
        if (sim_.axial()) {  // the axial characteristic grid (axial.enabled = 1), same dt
            const AxialGrid& ag = sim_.axial_grid();
            py::dict a;
            a["segments"] = ag.segments;
            a["depth"] = to_array(ag.node_depth);
            a["node_weight"] = to_array(ag.node_weight);
            a["segment_impedance"] = to_array(ag.seg_impedance);
            a["total_weight"] = ag.total_weight;
            py::list asecs;
            for (const AxialSectionSpan& span : ag.sections) {
                py::dict sd;
                sd["first_segment"] = span.first_segment;
                sd["cells"] = span.cells;
                sd["impedance"] = span.impedance;
                sd["cell_length"] = span.cell_length;
                sd["grid_travel_time"] = span.grid_travel_time;
                sd["travel_time"] = span.exact_travel_time;
                asecs.append(sd);
            }
            a["sections"] = asecs;
            d["axial"] = a;
        }
        return d;
    }

    py::dict run(double t_end, double output_interval, const py::dict& inputs, const py::object& profile_times,
                 const py::object& progress, const py::object& outputs) {
        RunSpec spec;
        if (!outputs.is_none()) {
            if (py::isinstance<py::str>(outputs)) throw py::value_error("outputs: give a list of names, not one string");
            for (auto item : outputs) {
                if (!py::isinstance<py::str>(item)) throw py::value_error("outputs: names must be strings");
                const VariableInfo& v = lookup(py::str(item));
                if (v.causality != Causality::Input && v.causality != Causality::Output)
                    throw py::value_error(std::string("outputs: '") + v.name + "' is a parameter; only inputs and "
                                          "outputs are recorded");
                if (std::find(spec.record.begin(), spec.record.end(), &v) != spec.record.end())
                    throw py::value_error(std::string("outputs: '") + v.name + "' is named twice");
                spec.record.push_back(&v);
            }
            if (spec.record.empty()) throw py::value_error("outputs: name at least one input or output to record");
        }
        spec.t_end = t_end;
        spec.output_interval = output_interval;
        for (auto item : inputs) {
            const std::string name = py::str(item.first);
            const VariableInfo& v = lookup(name);
            if (v.causality != Causality::Input) throw py::value_error("'" + name + "' is not an input");
            InputSchedule s;
            s.variable = &v;
            py::handle value = item.second;
            if (py::isinstance<py::tuple>(value) || py::isinstance<py::list>(value)) {
                auto seq = py::reinterpret_borrow<py::sequence>(value);
                if (seq.size() != 2)
                    throw py::value_error(name + ": give a constant or a pair (times, values)");
                s.times = to_vector(seq[0], name + " times");
                s.values = to_vector(seq[1], name + " values");
            } else {
                s.times = {0.0};
                s.values = {to_number(value, name)};
            }
            spec.inputs.push_back(std::move(s));
        }
        if (!profile_times.is_none()) spec.profile_times = to_vector(profile_times, "profile_times");
        Use use(*this);
        check_run(spec);
        // The run goes without the GIL; the callback takes it to look at Ctrl-C and call `progress`. An
        // exception there (KeyboardInterrupt, an error of `progress`) stops the run after a whole step and
        // is raised when the run has returned.
        std::exception_ptr pending;
        auto cb = [&progress, &pending](double f) {
            py::gil_scoped_acquire gil;
            try {
                if (PyErr_CheckSignals() != 0) throw py::error_already_set();
                if (!progress.is_none()) return !py::bool_(progress(f)).equal(py::bool_(false));
                return true;
            } catch (...) {
                pending = std::current_exception();
                return false;
            }
        };
        RunResult r;
        {
            py::gil_scoped_release release;
            r = drillstring::run(sim_, spec, cb);
        }
        if (pending) std::rethrow_exception(pending);
        py::dict d;
        d["time"] = to_array(r.time);
        for (std::size_t i = 0; i < r.variables.size(); ++i) d[r.variables[i]->name] = to_array(r.values[i]);
        d["profile_times"] = to_array(r.profile_times);
        const std::size_t nodes = sim_.grid().nodes();
        py::array_t<double> ps({static_cast<py::ssize_t>(r.profiles.size()), static_cast<py::ssize_t>(nodes)});
        py::array_t<double> pt({static_cast<py::ssize_t>(r.profiles.size()), static_cast<py::ssize_t>(nodes)});
        for (std::size_t k = 0; k < r.profiles.size(); ++k) {
            std::copy(r.profiles[k].speed.begin(), r.profiles[k].speed.end(), ps.mutable_data(k, 0));
            std::copy(r.profiles[k].torque.begin(), r.profiles[k].torque.end(), pt.mutable_data(k, 0));
        }
        d["profile_speed"] = ps;
        d["profile_torque"] = pt;
        d["profile_depth"] = to_array(sim_.grid().node_depth);
        return d;
    }

    // The work (steps × cells) and the memory of the recorded samples, before the run starts.
    void check_run(const RunSpec& spec) const {
        // Values run() refuses itself are left to it (its messages).
        if (!std::isfinite(spec.t_end) || !(spec.output_interval > 0.0) || !std::isfinite(spec.output_interval))
            return;
        const double span = spec.t_end - sim_.time();
        if (!(span > 0.0)) return;
        sim_.check_work("t_end = " + g(spec.t_end), std::ceil(span / sim_.dt()));
        const std::size_t recorded = 1 + recorded_variables(spec).size();  // time and the variables
        const double samples = std::floor(span / spec.output_interval) + 1.0;
        const double bytes = samples * static_cast<double>(recorded) * 8.0;
        if (!(bytes <= kMaxResultBytes)) {
            std::ostringstream os;
            os << "output_interval = " << g(spec.output_interval) << " s over " << g(span) << " s: " << g(samples)
               << " samples of " << recorded << " variables need " << g(bytes / (1ull << 30))
               << " GiB, more than the limit of " << g(kMaxResultBytes / (1ull << 30))
               << " GiB; use a longer output_interval";
            throw py::value_error(os.str());
        }
    }

    PyState get_state() const {
        Use use(*this);
        return {sim_.state(), sim_.grid_key()};
    }
    void set_state(const PyState& s) {
        Use use(*this);
        if (s.grid_key != sim_.grid_key()) throw py::value_error("state belongs to a simulator with another grid");
        sim_.set_state(s.state);
    }
    py::bytes serialize_state() const {
        Use use(*this);
        const auto bytes = sim_.serialize_state();
        return py::bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    }
    void deserialize_state(const py::bytes& b) {
        Use use(*this);
        const std::string s = b;
        const State st = deserialize(reinterpret_cast<const std::uint8_t*>(s.data()), s.size(), sim_.grid_key());
        sim_.set_state(st);
    }

    Simulator& sim() { return sim_; }
    const Simulator& sim() const { return sim_; }

private:
    Simulator sim_;
    mutable std::mutex mutex_;
    mutable std::atomic<std::thread::id> owner_{};
};

}  // namespace

// For bindings/torque_drag.cpp, which takes a case the way Core does.
Parameters ds_parameters_from(const py::dict& params, const py::object& sections, const py::object& profile) {
    return parameters_from(params, sections, profile);
}

PYBIND11_MODULE(_core, m) {
    m.doc() = "drillstring core: distributed torsional drill-string solver (C++/Eigen)";
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const ParameterError& e) {
            PyErr_SetString(PyExc_ValueError, e.what());
        } catch (const StateError& e) {
            PyErr_SetString(PyExc_ValueError, e.what());
        } catch (const LimitError& e) {
            PyErr_SetString(PyExc_ValueError, e.what());
        } catch (const DivergenceError& e) {
            PyErr_SetString(PyExc_FloatingPointError, e.what());
        }
    });

    // The top-drive controllers and the WOB law have their own translation unit (bindings/controllers.cpp).
    void ds_register_controllers(py::module_&);
    ds_register_controllers(m);
    void ds_register_autodriller(py::module_&);  // bindings/autodriller.cpp
    ds_register_autodriller(m);
    void ds_register_well(py::module_&);  // bindings/well.cpp
    ds_register_well(m);
    void ds_register_torque_drag(py::module_&);  // bindings/torque_drag.cpp
    ds_register_torque_drag(m);
    m.def("variable_table", []() {
        py::list out;
        for (std::size_t i = 0; i < variable_count(); ++i) {
            const VariableInfo& v = variable_table()[i];
            out.append(ds_bindings::variable_dict(v, to_string(v.causality), to_string(v.type), value_reference(i)));
        }
        return out;
    });
    m.def("instantiation_token", &instantiation_token);
    m.def(
        "bit_law_node",
        [](const py::dict& params, double M, double R, double weight, double guess) {
            if (!(M > 0.0) || !std::isfinite(M)) throw py::value_error("M: must be finite and > 0");
            if (!std::isfinite(R)) throw py::value_error("R: must be finite");
            Parameters p = parameters_from(params, py::none(), py::none());
            Inputs in;
            in.weight_on_bit = weight;
            validate(in);
            const BitLawNode n = solve_bit_law_node(*make_bit_law(p), in, M, R, guess);
            return py::make_tuple(n.omega, n.torque);
        },
        py::arg("parameters"), py::arg("M"), py::arg("R"), py::arg("weight"), py::arg("guess") = -1.0,
        "Solve (M + c_b)·ω + Q_bit(ω) = R for the bit law of `parameters` (bit.model) at this weight on bit: "
        "(ω, bit torque). The node the reduced models use.");
    m.def("state_format_version", []() { return kStateFormatVersion; });
    m.def(
        "vector_isa", []() { return std::string(isa_name(selected_isa())); },
        "The instruction set the core's hot loops run with: 'avx512', 'avx2' or 'portable' (the best this CPU "
        "supports, or lower when the environment variable DRILLSTRING_ISA asks for it).");
    // The C++ quantity reader of the FMU's case.file (drillstring/quantity.hpp), for the tests that hold it
    // to pint and to drillstring.units.
    m.def(
        "parse_quantity",
        [](const std::string& text, const std::string& key) {
            const Quantity q = parse_quantity(text, key);
            return py::make_tuple(q.value, py::tuple(py::cast(std::vector<int>(q.exponents.begin(), q.exponents.end()))));
        },
        py::arg("text"), py::arg("key") = "value",
        "The SI value of a quantity string and its exponents of kg, m, s, A, K, mol, cd, rad.");
    m.def("quantity_to_si", &quantity_to_si, py::arg("text"), py::arg("si_unit"), py::arg("key"),
          "The value of a quantity string in an SI unit; ValueError naming `key` otherwise.");

    m.def(
        "case_keys",
        []() {
            auto pairs = [](const auto& keys) {
                py::list out;
                for (const CaseKey& k : keys) out.append(py::make_tuple(k.key, k.unit));
                return out;
            };
            py::dict d;
            d["sections"] = pairs(kSectionKeys);
            d["well.intervals"] = pairs(kHoleIntervalKeys);
            d["side_friction_profile"] = pairs(kFrictionProfileKeys);
            return d;
        },
        "The keys of [[sections]], [[well.intervals]] and [side_friction_profile] with the SI unit of each "
        "(drillstring/case_keys.hpp): {table: [(key, unit), ...]}, unit '' for a string, '1' dimensionless.");

    m.def(
        "sections_of",
        [](const py::dict& params, const py::object& sections) {
            const Parameters p = parameters_from(params, sections, py::none());
            py::list out;
            for (const Section& s : p.effective_sections())
                if (s.length > 0.0) out.append(section_dict(s));
            return out;
        },
        py::arg("parameters"), py::arg("sections") = py::none(),
        "The sections a parameter set describes, with J, impedance, wave speed and travel time.");

    m.def(
        "natural_frequencies",
        [](const py::list& sections, const std::string& top, double top_inertia, double bit_inertia, int count) {
            std::vector<Section> secs;
            Parameters base;
            std::size_t i = 0;
            for (auto item : sections) secs.push_back(section_from_dict(item.cast<py::dict>(), i++, base));
            TopCondition tc;
            if (top == "clamped") tc = TopCondition::Clamped;
            else if (top == "free") tc = TopCondition::Free;
            else if (top == "inertia") tc = TopCondition::Inertia;
            else throw py::value_error("top: must be 'clamped', 'free' or 'inertia', got '" + top + "'");
            if (!(bit_inertia >= 0.0) || !std::isfinite(bit_inertia))
                throw py::value_error("bit_inertia: must be finite and >= 0");
            if (!(top_inertia >= 0.0) || !std::isfinite(top_inertia))
                throw py::value_error("top_inertia: must be finite and >= 0");
            return to_array(natural_frequencies(secs, tc, top_inertia, bit_inertia, count));
        },
        py::arg("sections"), py::arg("top") = "clamped", py::arg("top_inertia") = 0.0, py::arg("bit_inertia") = 0.0,
        py::arg("count") = 5, "Natural frequencies [rad/s] of an undamped string by transfer matrices.");

    py::class_<PyState>(m, "State", "A full copy of the simulator state (copyable; see Core.serialize_state).")
        .def("copy", [](const PyState& s) { return s; })
        .def("__copy__", [](const PyState& s) { return s; })
        .def("__deepcopy__", [](const PyState& s, py::dict) { return s; })
        .def("__eq__", [](const PyState& a, const PyState& b) { return a.grid_key == b.grid_key && a.state == b.state; })
        .def_property_readonly("step", [](const PyState& s) { return s.state.step; })
        .def_property_readonly("down", [](const PyState& s) { return to_array(s.state.down); })
        .def_property_readonly("up", [](const PyState& s) { return to_array(s.state.up); })
        .def_property_readonly("speed", [](const PyState& s) { return to_array(s.state.speed); })
        .def(
            "with_waves",
            [](const PyState& s, const py::object& down, const py::object& up, const py::object& speed) {
                PyState out = s;
                auto replace = [](std::vector<double>& dst, const py::object& src, const char* name) {
                    if (src.is_none()) return;
                    std::vector<double> v = to_vector(src, name);
                    if (v.size() != dst.size())
                        throw py::value_error(std::string(name) + ": must have length " + std::to_string(dst.size()));
                    for (double x : v)
                        if (!std::isfinite(x)) throw py::value_error(std::string(name) + ": must be finite");
                    dst = std::move(v);
                };
                replace(out.state.down, down, "down");
                replace(out.state.up, up, "up");
                replace(out.state.speed, speed, "speed");
                return out;
            },
            py::arg("down") = py::none(), py::arg("up") = py::none(), py::arg("speed") = py::none(),
            "A copy with the down-going (α) / up-going (β) invariants per segment or node speeds replaced.");

    py::class_<Core>(m, "Core", "The simulator facade: parameters → grid → step/advance → outputs, state copy/restore.")
        .def(py::init<const py::dict&, const py::object&, const py::object&, double, const py::object&>(),
             py::arg("parameters"), py::arg("sections") = py::none(), py::arg("side_friction_profile") = py::none(),
             py::arg("start_time") = 0.0, py::arg("well") = py::none())
        .def_property_readonly("dt", &Core::dt)
        .def_property_readonly("time", &Core::time)
        .def_property_readonly("step_count", &Core::step_count)
        .def("set_input", &Core::set_input, py::arg("name"), py::arg("value"))
        .def("get", &Core::get, py::arg("name"))
        .def("outputs", &Core::outputs)
        .def("parameters", &Core::parameters)
        .def("grid", &Core::grid)
        .def("profile", &Core::profile)
        .def("step", &Core::step, py::arg("n") = 1)
        .def("advance_to", &Core::advance_to, py::arg("t"))
        .def("reset", &Core::reset, py::arg("start_time") = 0.0)
        .def("run", &Core::run, py::arg("t_end"), py::arg("output_interval"), py::arg("inputs") = py::dict(),
             py::arg("profile_times") = py::none(), py::arg("progress") = py::none(), py::arg("outputs") = py::none())
        .def("get_state", &Core::get_state)
        .def("set_state", &Core::set_state, py::arg("state"))
        .def("serialize_state", &Core::serialize_state)
        .def("deserialize_state", &Core::deserialize_state, py::arg("data"));
}
