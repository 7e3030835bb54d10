#include <cstdio>
#include <cstring>
#include <set>
#include <string>

#include "harness.hpp"

// `core_tests` runs every case, `core_tests NAME` the case NAME (one ctest entry each), and
// `core_tests --list` prints the names one per line: the build runs it to register the ctest entries
// (discover_cases.cmake), so a TEST in any source file of this folder is a ctest case without a list to edit.
int main(int argc, char** argv) {
    std::set<std::string> names;
    for (const auto& c : harness::registry()) {
        if (!names.insert(c.name).second) {
            std::printf("two TESTs are named %s: names must be unique\n", c.name.c_str());
            return 2;
        }
    }
    if (argc > 1 && std::strcmp(argv[1], "--list") == 0) {
        for (const auto& c : harness::registry()) std::printf("%s\n", c.name.c_str());
        return 0;
    }
    int ran = 0, failed_cases = 0;
    for (const auto& c : harness::registry()) {
        if (argc > 1 && std::strcmp(argv[1], c.name.c_str()) != 0) continue;
        const int before = harness::failures();
        c.body();
        ++ran;
        const bool ok = harness::failures() == before;
        if (!ok) ++failed_cases;
        std::printf("%s %s\n", ok ? "PASS" : "FAIL", c.name.c_str());
    }
    if (ran == 0) {
        std::printf("no test named %s\n", argc > 1 ? argv[1] : "");
        return 2;
    }
    std::printf("%d passed, %d failed\n", ran - failed_cases, failed_cases);
    return failed_cases == 0 ? 0 : 1;
}
