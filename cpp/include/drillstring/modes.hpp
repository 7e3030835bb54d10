// Natural torsional frequencies of an undamped multi-section string by transfer matrices.
// For a uniform section of length L, with k = ω/c and state (θ, τ):
//   θ(L) =  cos kL·θ(0) − sin kL/(GJk)·τ(0),   τ(L) = GJk·sin kL·θ(0) + cos kL·τ(0).
// Top: clamped (θ = 0), free (τ = 0) or an inertia I_TD (τ = I_TD ω² θ); bit: inertia I_B
// (−I_B ω² θ = τ, I_B = 0 a free end). Roots of the end condition are bracketed on a fine frequency
// scan and refined by bisection. For one section with a clamped top this is kL·tan kL = ρJL/I_B.
#pragma once
#include <vector>

#include "section.hpp"

namespace drillstring {

enum class TopCondition { Clamped, Free, Inertia };

// The first `count` natural frequencies in rad/s, ascending.
std::vector<double> natural_frequencies(const std::vector<Section>& sections, TopCondition top, double top_inertia,
                                        double bit_inertia, int count);

}  // namespace drillstring
