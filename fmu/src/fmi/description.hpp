// What every FMU of this project has in common in its modelDescription.xml and the FMI layer relies on:
// the value reference of FMI 3's independent variable, the log categories and the default experiment.
// The generator (fmu/generator) and the binaries compile this same file, so the description cannot drift
// from the code.
#pragma once
#include <cstdint>

namespace drillstring::fmu {

// FMI 3's independent variable.
inline constexpr std::uint32_t kTimeValueReference = 0;

// Log categories, in the order of LogCategories in modelDescription.xml.
enum LogCategory : int { kLogEvents = 0, kLogStatusWarning, kLogStatusError, kLogCalls, kLogCategoryCount };
struct LogCategoryInfo {
    const char* name;
    const char* description;
};
const LogCategoryInfo& log_category(int index);
// -1 if `name` is not a category.
int find_log_category(const char* name);

// DefaultExperiment.
inline constexpr double kDefaultStartTime = 0.0;
inline constexpr double kDefaultStopTime = 10.0;
inline constexpr double kDefaultStepSize = 1e-3;

}  // namespace drillstring::fmu
