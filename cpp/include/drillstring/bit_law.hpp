// Bit-rock torque laws, pluggable at the bit node. A law contributes to the bit node's problem
// M·ω + Q(ω) = R (friction.hpp): a viscous part (added to M), a static capacity and a sliding torque.
//
//   None               bit off bottom: no torque.
//   VelocityWeakening  seed 002 (Navarro-López & Cortés 2007):
//                      T = c_b·ω + W·R_b·μ_b(ω)·sgn ω,  μ_b(u) = μ_c + (μ_s − μ_c)·exp(−γ·u),
//                      set-valued at ω = 0: the bit stays stuck while |torque| ≤ W·R_b·μ_s.
#pragma once
#include <cmath>
#include <memory>

#include "io_types.hpp"
#include "parameters.hpp"

namespace drillstring {

class BitLaw {
public:
    virtual ~BitLaw() = default;
    virtual double viscous() const = 0;                          // N·m·s/rad
    virtual double static_capacity(const Inputs& in) const = 0;  // N·m
    // Sliding torque magnitude at speed u > 0 and its slope d/du.
    virtual double sliding_torque(double u, const Inputs& in, double& slope) const = 0;
    virtual double sliding_floor(const Inputs& in) const = 0;    // lower bound of sliding_torque
    virtual double sliding_at_zero(const Inputs& in) const = 0;  // limit u → 0+
};

class NoBit final : public BitLaw {
public:
    double viscous() const override { return 0.0; }
    double static_capacity(const Inputs&) const override { return 0.0; }
    double sliding_torque(double, const Inputs&, double& slope) const override {
        slope = 0.0;
        return 0.0;
    }
    double sliding_floor(const Inputs&) const override { return 0.0; }
    double sliding_at_zero(const Inputs&) const override { return 0.0; }
};

class VelocityWeakeningBit final : public BitLaw {
public:
    VelocityWeakeningBit(double radius, double mu_static, double mu_coulomb, double decay, double viscous)
        : r_(radius), mu_s_(mu_static), mu_c_(mu_coulomb), gamma_(decay), c_b_(viscous) {}
    double viscous() const override { return c_b_; }
    double static_capacity(const Inputs& in) const override { return in.weight_on_bit * r_ * mu_s_; }
    double sliding_torque(double u, const Inputs& in, double& slope) const override {
        const double e = std::exp(-gamma_ * u);
        const double wr = in.weight_on_bit * r_;
        slope = -wr * (mu_s_ - mu_c_) * gamma_ * e;
        return wr * (mu_c_ + (mu_s_ - mu_c_) * e);
    }
    double sliding_floor(const Inputs& in) const override {
        return in.weight_on_bit * r_ * std::min(mu_s_, mu_c_);
    }
    double sliding_at_zero(const Inputs& in) const override { return in.weight_on_bit * r_ * mu_s_; }

private:
    double r_, mu_s_, mu_c_, gamma_, c_b_;
};

// The torsional side of the regenerative bit (bit.model 2) for one step: T_b = C·sgn ω with the capacity
// C = ½a²ε·d + ½μγa·W_f from the axial solve of the same step; set-valued at ω = 0 (|T_b| ≤ C).
class CapacityBit final : public BitLaw {
public:
    explicit CapacityBit(double capacity) : c_(capacity) {}
    double viscous() const override { return 0.0; }
    double static_capacity(const Inputs&) const override { return c_; }
    double sliding_torque(double, const Inputs&, double& slope) const override {
        slope = 0.0;
        return c_;
    }
    double sliding_floor(const Inputs&) const override { return c_; }
    double sliding_at_zero(const Inputs&) const override { return c_; }

private:
    double c_;
};

std::unique_ptr<BitLaw> make_bit_law(const Parameters& p);

}  // namespace drillstring
