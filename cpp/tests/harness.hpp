// A minimal test harness: TEST(name) registers a case; CHECK/CHECK_NEAR record failures with their line.
// `core_tests NAME` runs one case, `core_tests` runs all, `core_tests --list` names them (see main.cpp).
#pragma once
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace harness {

struct Case {
    std::string name;
    std::function<void()> body;
};
inline std::vector<Case>& registry() {
    static std::vector<Case> cases;
    return cases;
}
inline int& failures() {
    static int n = 0;
    return n;
}
struct Registrar {
    Registrar(const char* name, std::function<void()> body) { registry().push_back({name, std::move(body)}); }
};

}  // namespace harness

#define TEST(name)                                                       \
    static void test_##name();                                           \
    static harness::Registrar registrar_##name(#name, &test_##name);    \
    static void test_##name()

#define CHECK(cond)                                                                     \
    do {                                                                                \
        if (!(cond)) {                                                                  \
            std::printf("  %s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond);     \
            ++harness::failures();                                                      \
        }                                                                               \
    } while (0)

#define CHECK_NEAR(a, b, tol)                                                                       \
    do {                                                                                            \
        const double va_ = (a), vb_ = (b);                                                          \
        if (!(std::abs(va_ - vb_) <= (tol))) {                                                      \
            std::printf("  %s:%d: CHECK_NEAR failed: %s = %.17g, %s = %.17g, tol %.3g\n", __FILE__, \
                        __LINE__, #a, va_, #b, vb_, static_cast<double>(tol));                      \
            ++harness::failures();                                                                  \
        }                                                                                           \
    } while (0)

#define CHECK_THROWS_NAMING(expr, exception_type, needle)                                                  \
    do {                                                                                                  \
        bool thrown_ = false;                                                                             \
        try {                                                                                             \
            expr;                                                                                         \
        } catch (const exception_type& e_) {                                                              \
            thrown_ = std::string(e_.what()).find(needle) != std::string::npos;                          \
            if (!thrown_) std::printf("  %s:%d: message '%s' lacks '%s'\n", __FILE__, __LINE__, e_.what(), needle); \
        }                                                                                                 \
        if (!thrown_) {                                                                                   \
            std::printf("  %s:%d: expected %s naming '%s' from %s\n", __FILE__, __LINE__, #exception_type, \
                        needle, #expr);                                                                   \
            ++harness::failures();                                                                        \
        }                                                                                                 \
    } while (0)
