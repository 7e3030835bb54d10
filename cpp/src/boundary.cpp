#include "drillstring/boundary.hpp"

#include "drillstring/coupled_friction.hpp"
#include "drillstring/friction.hpp"

namespace drillstring {
namespace {

bool uses_stick_band(const Parameters& p) {
    return p.side_friction_model == static_cast<int>(SideFrictionModel::StickBand) &&
           p.side_friction_transition_speed > 0.0;
}

// Side friction only (an end node's half-cell): the closed-form laws of friction.hpp, or the coupled law.
NodeSolution side_friction_node(double M, double R, double c_s, double c_d, double omega_prev, double omega_c,
                                bool band, const EndContact* contact) {
    if (contact)
        return solve_coupled_node(M, R, c_s, c_d, omega_c, contact->radius, *contact->cross, omega_prev, band);
    if (band) {
        const double omega = band_node_speed(R, c_s, c_d, 1.0 / M, omega_c, omega_prev);
        return {omega, band_reaction(R, omega, M, c_s, c_d, omega_c)};
    }
    const double omega = coulomb_node_speed(R, c_s, c_d, coulomb_constants(c_s, c_d, M, omega_c), omega_prev);
    if (omega == 0.0) return {0.0, R};
    double slope = 0.0;
    return {omega, sign_of(omega) * side_sliding_torque(std::abs(omega), c_s, c_d, omega_c, slope)};
}

}  // namespace

EndNodeResult solve_top(const Parameters& p, const Grid& g, const Inputs& in, double beta_in, double omega_prev,
                        double wave_torque_prev, const EndContact* contact) {
    const double z = g.seg_impedance.front();
    const double d = g.node_viscous.front(), c_s = g.node_static.front(), c_d = g.node_dynamic.front();
    const double omega_c = p.side_friction_transition_speed;
    const bool band = uses_stick_band(p);
    EndNodeResult r{};
    switch (static_cast<TopDriveMode>(p.topdrive_mode)) {
        case TopDriveMode::MotorTorque: {
            const double I = p.topdrive_inertia;
            const double h = g.update_interval();
            const double M = I > 0.0 ? I / h + 0.5 * z + d : z + d;
            const double R = I > 0.0 ? I * omega_prev / h + in.motor_torque - 0.5 * (beta_in + wave_torque_prev)
                                     : in.motor_torque - beta_in;
            const NodeSolution s = side_friction_node(M, R, c_s, c_d, omega_prev, omega_c, band, contact);
            r.omega = s.omega;
            r.wave_torque = beta_in + z * s.omega;
            r.torque = r.wave_torque + s.reaction + d * s.omega;
            r.side_friction = s.reaction;
            break;
        }
        case TopDriveMode::PrescribedSpeed: {
            r.omega = in.speed_command;
            // A prescribed speed slides (band: against C_s below ω_c).
            const double q = contact ? coupled_sliding_reaction(r.omega, c_s, c_d, omega_c, contact->radius,
                                                                *contact->cross, band)
                             : r.omega == 0.0 ? 0.0
                             : band ? sign_of(r.omega) * (std::abs(r.omega) > omega_c ? c_d : c_s)
                                    : sign_of(r.omega) * c_d;
            r.wave_torque = beta_in + z * r.omega;
            r.torque = r.wave_torque + q + d * r.omega;
            r.side_friction = q;
            break;
        }
        case TopDriveMode::ViscousCoupling: {
            const double ca = p.topdrive_coupling_damping;
            const double M = z + d + ca;
            const double R = ca * in.speed_command - beta_in;
            const NodeSolution s = side_friction_node(M, R, c_s, c_d, omega_prev, omega_c, band, contact);
            r.omega = s.omega;
            r.wave_torque = beta_in + z * s.omega;
            r.torque = ca * (in.speed_command - s.omega);
            r.side_friction = s.reaction;
            break;
        }
    }
    r.outgoing = beta_in + 2.0 * z * r.omega;
    return r;
}

EndNodeResult solve_bit(const Parameters& p, const Grid& g, const BitLaw& law, const Inputs& in, double alpha_in,
                        double omega_prev, double wave_torque_prev, const EndContact* contact) {
    const double z = g.seg_impedance.back();
    const std::size_t n = g.segments;
    const double d = g.node_viscous[n];
    double c_s_side = g.node_static[n], c_d_side = g.node_dynamic[n];
    // Coupled side friction: while the bit end moves axially its half-cell's friction is smooth in ω
    // (coupled_friction.hpp) and only the bit law is set-valued; at axial rest it keeps what the axial
    // reaction leaves of the friction disc.
    const bool smooth_side = contact && contact->cross->speed != 0.0;
    const double c_s_smooth = c_s_side, c_d_smooth = c_d_side;
    if (smooth_side) {
        c_s_side = 0.0;
        c_d_side = 0.0;
    } else if (contact) {
        const double scale = disc_remainder(contact->cross->share);
        c_s_side *= scale;
        c_d_side *= scale;
    }
    const double I = p.bit_inertia, c_b = law.viscous();
    const double h = g.update_interval();
    const double M = I > 0.0 ? I / h + 0.5 * z + d + c_b : z + d + c_b;
    const double R = I > 0.0 ? I * omega_prev / h + 0.5 * (alpha_in + wave_torque_prev) : alpha_in;
    const double c_s_bit = law.static_capacity(in);
    const double omega_c = p.side_friction_transition_speed;
    auto side_torque = [&](double u, double& slope) {
        return smooth_side ? coupled_smooth_reaction(u, c_s_smooth, c_d_smooth, omega_c, contact->radius,
                                                     std::abs(contact->cross->speed), slope)
                           : side_sliding_torque(u, c_s_side, c_d_side, omega_c, slope);
    };
    // The bit law's torque at the last speed it was asked for: a solve often ends on the speed it last evaluated
    // (solve_sliding_speed), and the reaction and the bit's share of it below are taken there (an exp not taken
    // again; the law is a pure function).
    double last_u = -1.0, last_bit = 0.0, last_slope = 0.0;
    auto bit_torque = [&](double u, double& slope) {
        if (u != last_u) {
            last_bit = law.sliding_torque(u, in, last_slope);
            last_u = u;
        }
        slope = last_slope;
        return last_bit;
    };
    auto f = [&](double u, double& slope) {
        double side_slope = 0.0;
        const double side = side_torque(u, side_slope);
        const double bit = bit_torque(u, slope);
        slope += side_slope;
        return side + bit;
    };
    NodeSolution s;
    if (uses_stick_band(p)) {
        // The stick band on the side half-cell (on the contact speed while the bit end moves axially), beside
        // the bit law: C_s·(direction) in the band, C_d beyond; see solve_band_node.
        const double k = contact ? contact->radius : 1.0;
        const double w = smooth_side ? std::abs(contact->cross->speed) : 0.0;
        auto side_const = [&](double u, double cap) {
            if (!smooth_side) return cap;
            const double ku = k * u;
            return cap * ku / std::sqrt(ku * ku + w * w);
        };
        auto contact_speed = [&](double u) {
            const double ku = k * u;
            return std::sqrt(ku * ku + w * w);
        };
        auto f_band = [&](double u, double& slope) {
            double side_slope = 0.0;
            const double side = smooth_side ? coupled_smooth_reaction(u, c_s_smooth, c_s_smooth, 0.0, k, w, side_slope)
                                            : side_const(u, c_s_side);
            const double bit = bit_torque(u, slope);
            slope += side_slope;
            return side + bit;
        };
        auto f_out = [&](double u, double& slope) {
            double side_slope = 0.0;
            const double side = smooth_side ? coupled_smooth_reaction(u, c_d_smooth, c_d_smooth, 0.0, k, w, side_slope)
                                            : side_const(u, c_d_side);
            const double bit = bit_torque(u, slope);
            slope += side_slope;
            return side + bit;
        };
        const double floor_bit = law.sliding_floor(in);
        s = solve_band_node(M, R, c_s_side + c_s_bit, true, (smooth_side ? 0.0 : c_s_side) + floor_bit,
                            (smooth_side ? 0.0 : c_d_side) + floor_bit, f_band, f_out, contact_speed, k * omega_c, omega_prev);
    } else {
        const double f0 = (smooth_side ? 0.0 : omega_c > 0.0 ? c_s_side : c_d_side) + law.sliding_at_zero(in);
        s = solve_node(M, R, c_s_side + c_s_bit, f0, c_d_side + law.sliding_floor(in), f, omega_prev,
                       std::abs(omega_prev));
    }
    double q_bit;
    if (s.omega == 0.0) {
        const double cap = c_s_side + c_s_bit;  // share the reaction by static capacity
        q_bit = cap > 0.0 ? s.reaction * c_s_bit / cap : 0.0;
    } else {
        double slope = 0.0;
        q_bit = sign_of(s.omega) * bit_torque(std::abs(s.omega), slope);
    }
    EndNodeResult r{};
    r.omega = s.omega;
    r.wave_torque = alpha_in - z * s.omega;
    r.torque = c_b * s.omega + q_bit;
    r.outgoing = alpha_in - 2.0 * z * s.omega;
    r.side_friction = s.reaction - q_bit;
    return r;
}

BitLawNode solve_bit_law_node(const BitLaw& law, const Inputs& in, double M, double R, double guess) {
    auto f = [&](double u, double& slope) { return law.sliding_torque(u, in, slope); };
    const NodeSolution s = solve_node(M + law.viscous(), R, law.static_capacity(in), law.sliding_at_zero(in),
                                      law.sliding_floor(in), f, 0.0, guess);
    return {s.omega, law.viscous() * s.omega + s.reaction};
}

std::unique_ptr<BitLaw> make_bit_law(const Parameters& p) {
    switch (static_cast<BitModel>(p.bit_model)) {
        case BitModel::VelocityWeakening:
            return std::make_unique<VelocityWeakeningBit>(p.bit_radius, p.bit_static_friction_coefficient,
                                                          p.bit_coulomb_friction_coefficient, p.bit_friction_decay,
                                                          p.bit_viscous_damping);
        case BitModel::Regenerative:  // per step from the axial solve (CapacityBit)
        case BitModel::None: break;
    }
    return std::make_unique<NoBit>();
}

}  // namespace drillstring
