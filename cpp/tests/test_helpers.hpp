#pragma once
#include "drillstring/simulator.hpp"

namespace testing_support {

// A uniform, frictionless, undamped string: top held still (mode 1, speed 0), free bit.
inline drillstring::Parameters lossless(double length = 1000.0, double cell = 10.0) {
    drillstring::Parameters p;
    p.topdrive_mode = static_cast<int>(drillstring::TopDriveMode::PrescribedSpeed);
    p.pipe_length = length;
    p.bha_length = 0.0;
    p.well_inclination = 0.0;
    p.damping_viscous = 0.0;
    p.bit_inertia = 0.0;
    p.solver_cell_length = cell;
    return p;
}

}  // namespace testing_support
