// The variable table: the single source of every public name. The Python package, the FMI glue and the
// generated modelDescription.xml all read this table; the FMU instantiation token is a hash of it.
// Value references are the 1-based position in the table (0 is kept for FMI 3's `time`).
#pragma once
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "io_types.hpp"
#include "parameters.hpp"

namespace drillstring {

enum class Causality { Parameter, CalculatedParameter, Input, Output };
enum class VarType { Real, Integer };

struct VariableInfo {
    const char* name;
    Causality causality;
    VarType type;
    const char* unit;   // "" = dimensionless
    const char* description;
    double start;       // default / start value (NaN for outputs)
    double min;         // allowed range
    double max;
    bool min_inclusive;
    // Exactly one of these is set, according to causality/type.
    double Parameters::*real_parameter;
    int Parameters::*integer_parameter;
    double Inputs::*input;
    double Outputs::*output;
};

// All variables, in value-reference order (vr = index + 1).
const VariableInfo* variable_table();
std::size_t variable_count();
std::uint32_t value_reference(std::size_t index);  // index + 1
const VariableInfo* find_variable(std::string_view name);
const VariableInfo* find_variable(std::uint32_t value_reference);
std::optional<std::size_t> variable_index(std::string_view name);

// A hash of the table (names, causalities, types, units, ranges, defaults), formatted as a GUID
// "{8-4-4-4-12}". Used as FMI 2 guid and FMI 3 instantiationToken.
std::string instantiation_token();

// Checks value against the variable's range (and integrality); throws ParameterError naming it.
void check_range(const VariableInfo& v, double value);

// Read / write a parameter by table entry. Setting checks the range of that one variable.
double get_parameter(const Parameters& p, const VariableInfo& v);
void set_parameter(Parameters& p, const VariableInfo& v, double value);
double get_input(const Inputs& in, const VariableInfo& v);
void set_input(Inputs& in, const VariableInfo& v, double value);
double get_output(const Outputs& out, const VariableInfo& v);

const char* to_string(Causality c);
const char* to_string(VarType t);

}  // namespace drillstring
