#include <cstring>

#include "harness.hpp"

int main(int argc, char** argv) {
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
