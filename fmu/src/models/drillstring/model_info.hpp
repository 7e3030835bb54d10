// What the DrillString FMU adds to the core's variable table (cpp/include/drillstring/variables.hpp), and
// the facts about the model that both its instance and the modelDescription.xml generator need. The
// generator and the binaries compile this same file, so the description cannot drift from the code.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

namespace drillstring::fmu {

inline constexpr const char* kModelIdentifier = "DrillString";
inline constexpr const char* kModelName = "DrillString";
inline constexpr const char* kModelDescription =
    "Torsional drill-string dynamics: exact characteristic-grid wave solver with set-valued side and bit "
    "friction (drillstring core)";

// Variables of the FMU layer only, outside the core table. Their value references start at 1000 so that
// growth of the core table (vr = 1 ... variable_count()) never moves them.
enum class ExtraType { String };
struct ExtraVariable {
    const char* name;
    std::uint32_t value_reference;
    ExtraType type;
    const char* causality;    // "parameter"
    const char* variability;  // "fixed"
    const char* start;
    const char* description;
};
inline constexpr std::uint32_t kCaseFileValueReference = 1000;
const ExtraVariable* extra_variables();
std::size_t extra_variable_count();
const ExtraVariable* find_extra_variable(std::uint32_t value_reference);

// The GUID (FMI 2) / instantiationToken (FMI 3): a hash of drillstring::instantiation_token() (itself a
// hash of the core table) and of the FMU's own variables, "{8-4-4-4-12}".
std::string instantiation_token();

}  // namespace drillstring::fmu
