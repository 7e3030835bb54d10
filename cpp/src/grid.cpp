#include "drillstring/grid.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "drillstring/errors.hpp"
#include "drillstring/well_friction.hpp"
#include "drillstring/limits.hpp"

namespace drillstring {
namespace {

// Static/dynamic side-friction torque per metre at depth x in section s.
struct FrictionLaw {
    const Parameters& p;
    double static_at(double x, const Section& s) const { return value(x, s, true); }
    double dynamic_at(double x, const Section& s) const { return value(x, s, false); }

private:
    double value(double x, const Section& s, bool is_static) const {
        if (!p.well.empty()) return 0.0;  // from the well instead (apply_well_friction)
        const FrictionProfile& fp = p.side_friction_profile;
        if (!fp.empty()) return interpolate(fp.depth, is_static ? fp.static_torque : fp.dynamic_torque, x);
        const double mu = is_static ? p.side_friction_static_coefficient : p.side_friction_dynamic_coefficient;
        const double normal = s.buoyed_weight_per_length(p.mud_density) * std::sin(p.well_inclination);
        return mu * std::abs(normal) * s.contact_radius();
    }
    static double interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
        if (x <= xs.front()) return ys.front();
        if (x >= xs.back()) return ys.back();
        const auto it = std::upper_bound(xs.begin(), xs.end(), x);
        const std::size_t i = static_cast<std::size_t>(it - xs.begin());
        const double w = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
        return ys[i - 1] + w * (ys[i] - ys[i - 1]);
    }
};

}  // namespace

double Grid::total_static_capacity() const {
    return std::accumulate(node_static.begin(), node_static.end(), 0.0);
}

std::vector<double> lump_to_nodes(const std::vector<double>& per_segment, std::vector<double>* above) {
    const std::size_t n = per_segment.size();
    std::vector<double> nodes(n + 1, 0.0);
    if (above) above->assign(n + 1, 0.0);
    for (std::size_t s = 0; s < n; ++s) {
        const double half = 0.5 * per_segment[s];
        nodes[s] += half;
        nodes[s + 1] += half;
        if (above) (*above)[s + 1] = half;
    }
    return nodes;
}

Grid build_grid(const Parameters& p) {
    validate(p);
    std::vector<Section> secs;
    for (const Section& s : p.effective_sections())
        if (s.length > 0.0) secs.push_back(s);

    double c_max = 0.0, total_time = 0.0;
    for (const Section& s : secs) {
        c_max = std::max(c_max, s.wave_speed());
        total_time += s.travel_time();
    }
    const double dt_target = p.solver_cell_length / c_max;
    // The cell count and its memory are checked before anything is allocated.
    double total_cells = 0.0;
    for (const Section& s : secs) total_cells += std::max(1.0, std::round(s.travel_time() / dt_target));
    check_grid_memory(p, total_cells, "torsional");
    if (total_cells > static_cast<double>(kMaxNodes)) {
        std::ostringstream os;
        os << "gives more than " << kMaxNodes << " cells; must be at least about "
           << p.solver_cell_length * total_cells / static_cast<double>(kMaxNodes) << " m for this string";
        throw ParameterError("solver.cell_length", os.str());
    }
    std::vector<std::size_t> cells;
    for (const Section& s : secs)
        cells.push_back(static_cast<std::size_t>(std::max(1.0, std::round(s.travel_time() / dt_target))));

    Grid g;
    g.segments = static_cast<std::size_t>(total_cells);
    g.dt = total_time / total_cells;
    g.seg_impedance.resize(g.segments);
    g.seg_length.resize(g.segments);
    std::vector<double> seg_fs(g.segments), seg_fd(g.segments);
    const FrictionLaw law{p};
    std::size_t j = 0;
    double depth = 0.0;
    g.node_depth.assign(1, 0.0);
    for (std::size_t k = 0; k < secs.size(); ++k) {
        const Section& s = secs[k];
        const double dx = s.length / static_cast<double>(cells[k]);
        g.sections.push_back({j, cells[k], s.impedance(), dx, static_cast<double>(cells[k]) * g.dt,
                              s.travel_time()});
        for (std::size_t c = 0; c < cells[k]; ++c, ++j) {
            const double mid = depth + (static_cast<double>(c) + 0.5) * dx;
            g.seg_impedance[j] = s.impedance();
            g.seg_length[j] = dx;
            seg_fs[j] = law.static_at(mid, s);
            seg_fd[j] = law.dynamic_at(mid, s);
            g.node_depth.push_back(depth + static_cast<double>(c + 1) * dx);
        }
        depth += s.length;
        g.node_depth.back() = depth;  // no round-off drift at section ends
    }

    // Half-cells onto the nodes: per segment the friction per metre × Δx and the viscous k_t·ρJΔx
    // (ρJΔx = ζ·dt).
    std::vector<double> fs(g.segments), fd(g.segments), visc(g.segments);
    for (std::size_t s = 0; s < g.segments; ++s) {
        fs[s] = g.seg_length[s] * seg_fs[s];
        fd[s] = g.seg_length[s] * seg_fd[s];
        visc[s] = p.damping_viscous * g.dt * g.seg_impedance[s];
    }
    g.node_static = lump_to_nodes(fs, &g.node_static_above);
    g.node_dynamic = lump_to_nodes(fd, &g.node_dynamic_above);
    g.node_viscous = lump_to_nodes(visc);
    if (!p.well.empty()) apply_well_friction(p, g);
    mark_uniform_friction(g);
    split_node_friction(g);
    return g;
}

void mark_uniform_friction(Grid& g) {
    for (SectionSpan& span : g.sections) {
        span.uniform_friction = true;
        for (std::size_t j = span.first_segment + 2; j < span.first_segment + span.cells; ++j)
            span.uniform_friction &= g.node_static[j] == g.node_static[j - 1] &&
                                     g.node_dynamic[j] == g.node_dynamic[j - 1];
    }
}

void split_node_friction(Grid& g) {
    g.lattice_static.assign(g.node_static);
    g.lattice_dynamic.assign(g.node_dynamic);
}

}  // namespace drillstring
