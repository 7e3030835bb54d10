// One pipe section (drill pipe, heavy-weight pipe, collars, ...) and the torsional quantities derived
// from it: polar moment J = π/32·(OD⁴ − ID⁴), wave speed c = sqrt(G/ρ), impedance ζ = J·sqrt(G·ρ),
// one-way travel time T = L/c; and the axial ones (Young's modulus E).
#pragma once
#include <cmath>
#include <string>

namespace drillstring {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kGravity = 9.80665;  // m/s², standard gravity

struct Section {
    std::string name = "section";
    double length = 0.0;          // m
    double outer_diameter = 0.0;  // m
    double inner_diameter = 0.0;  // m
    double density = 7850.0;      // kg/m³
    double shear_modulus = 79.3e9;  // Pa
    double youngs_modulus = 0.0;    // Pa (axial waves); 0 = material.youngs_modulus

    double polar_moment() const {
        const double o2 = outer_diameter * outer_diameter, i2 = inner_diameter * inner_diameter;
        return kPi / 32.0 * (o2 * o2 - i2 * i2);
    }
    double area() const {
        return kPi / 4.0 * (outer_diameter * outer_diameter - inner_diameter * inner_diameter);
    }
    double wave_speed() const { return std::sqrt(shear_modulus / density); }
    double impedance() const { return polar_moment() * std::sqrt(shear_modulus * density); }
    double travel_time() const { return length / wave_speed(); }
    // Axial: wave speed sqrt(E/ρ), impedance A·sqrt(E·ρ) [N·s/m], travel time L/c_a.
    double axial_wave_speed() const { return std::sqrt(youngs_modulus / density); }
    double axial_impedance() const { return area() * std::sqrt(youngs_modulus * density); }
    double axial_travel_time() const { return length / axial_wave_speed(); }
    // Buoyed weight per metre in mud of density `mud_density`.
    double buoyed_weight_per_length(double mud_density) const {
        return (density - mud_density) * kGravity * area();
    }
};

// Throws ParameterError naming `prefix + ".length"` etc. when a section is not physical.
void validate_section(const Section& s, const std::string& prefix, bool allow_zero_length);

}  // namespace drillstring
