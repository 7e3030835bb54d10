#include "drillstring/modes.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "drillstring/errors.hpp"

namespace drillstring {
namespace {

Eigen::Matrix2d section_matrix(const Section& s, double omega) {
    const double gj = s.shear_modulus * s.polar_moment();
    const double k = omega / s.wave_speed();
    const double kl = k * s.length;
    const double c = std::cos(kl), sn = std::sin(kl);
    Eigen::Matrix2d m;
    // sin(kL)/(GJk) → L/GJ as k → 0
    const double sinc_term = std::abs(k) > 1e-300 ? sn / (gj * k) : s.length / gj;
    m << c, -sinc_term, gj * k * sn, c;
    return m;
}

double end_condition(const std::vector<Section>& sections, TopCondition top, double top_inertia, double bit_inertia,
                     double omega) {
    Eigen::Vector2d state = Eigen::Vector2d::Zero();
    switch (top) {
        case TopCondition::Clamped: state << 0.0, 1.0; break;
        case TopCondition::Free: state << 1.0, 0.0; break;
        case TopCondition::Inertia: state << 1.0, top_inertia * omega * omega; break;
    }
    for (const Section& s : sections) state = section_matrix(s, omega) * state;
    return state(1) + bit_inertia * omega * omega * state(0);
}

}  // namespace

std::vector<double> natural_frequencies(const std::vector<Section>& sections, TopCondition top, double top_inertia,
                                        double bit_inertia, int count) {
    if (sections.empty()) throw ParameterError("sections", "must not be empty");
    if (count < 1 || count > 10000) throw ParameterError("count", "must be in [1, 10000]");
    double travel = 0.0;
    for (std::size_t i = 0; i < sections.size(); ++i) {
        validate_section(sections[i], "sections[" + std::to_string(i) + "]", false);
        travel += sections[i].travel_time();
    }
    // Modes are spaced by about π/travel; scan at 1/200 of that, and below the first mode more finely.
    const double spacing = kPi / travel;
    const double h = spacing / 200.0;
    std::vector<double> roots;
    double w_lo = 1e-9 * spacing;
    double f_lo = end_condition(sections, top, top_inertia, bit_inertia, w_lo);
    for (long i = 1; static_cast<int>(roots.size()) < count && i < 200L * (count + 10) * 50; ++i) {
        const double w_hi = static_cast<double>(i) * h;
        const double f_hi = end_condition(sections, top, top_inertia, bit_inertia, w_hi);
        if ((f_lo < 0.0) != (f_hi < 0.0)) {
            double a = w_lo, b = w_hi, fa = f_lo;
            for (int it = 0; it < 200 && b - a > 1e-15 * b; ++it) {
                const double m = 0.5 * (a + b);
                const double fm = end_condition(sections, top, top_inertia, bit_inertia, m);
                if ((fm < 0.0) == (fa < 0.0)) { a = m; fa = fm; } else { b = m; }
            }
            roots.push_back(0.5 * (a + b));
        }
        w_lo = w_hi;
        f_lo = f_hi;
    }
    return roots;
}

}  // namespace drillstring
