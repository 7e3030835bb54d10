#include "fmi/description.hpp"

#include <cstring>

namespace drillstring::fmu {
namespace {

const LogCategoryInfo kCategories[kLogCategoryCount] = {
    {"logEvents", "Life cycle: instantiation, initialisation (built grid, case file), termination, reset"},
    {"logStatusWarning", "Calls that return Warning, with the reason"},
    {"logStatusError", "Calls that return Error, with the reason (logged even when loggingOn is false, "
                       "unless switched off with SetDebugLogging)"},
    {"logCalls", "Every FMI call with its arguments (verbose)"},
};

}  // namespace

const LogCategoryInfo& log_category(int index) { return kCategories[index]; }

int find_log_category(const char* name) {
    if (!name) return -1;
    for (int i = 0; i < kLogCategoryCount; ++i)
        if (std::strcmp(kCategories[i].name, name) == 0) return i;
    return -1;
}

}  // namespace drillstring::fmu
