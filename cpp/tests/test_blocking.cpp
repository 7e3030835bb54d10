// Steps done in pairs (one sweep for two steps) must give exactly the state of single steps.
#include "drillstring/simulator.hpp"
#include "harness.hpp"

using namespace drillstring;

TEST(paired_steps_equal_single_steps_bit_for_bit) {
    int checked = 0;
    for (int mode = 0; mode < 3; ++mode)
        for (int bit_model = 0; bit_model < 2; ++bit_model)
            for (double omega_c : {0.0, 0.3})
                for (bool profile : {false, true}) {
                    Parameters p;
                    p.topdrive_mode = mode;
                    p.bit_model = bit_model;
                    p.bit_inertia = bit_model ? 60.0 : 0.0;
                    p.well_inclination = 0.6;
                    p.side_friction_transition_speed = omega_c;
                    p.damping_viscous = 0.01;
                    p.solver_cell_length = 0.25;  // ~8,700 nodes: pairs are used, over several chunks
                    p.sections = {{"pipe", 1700.0, 0.127, 0.10861, 7850.0, 79.3e9},
                                  {"hwdp", 300.0, 0.127, 0.0762, 7850.0, 79.3e9},
                                  {"collars", 180.0, 0.1715, 0.0714, 7850.0, 79.3e9}};
                    if (profile)
                        p.side_friction_profile = {{0.0, 900.0, 2180.0}, {2.0, 9.0, 4.0}, {1.5, 6.0, 3.0}};
                    Simulator single(p), paired(p);
                    Inputs in;
                    in.motor_torque = 9000.0;
                    in.speed_command = 6.0;
                    in.weight_on_bit = 40000.0;
                    single.set_inputs(in);
                    paired.set_inputs(in);
                    for (int k = 0; k < 8; ++k) {
                        for (int i = 0; i < 301; ++i) single.step();
                        paired.step(301);  // 150 pairs and one single step
                    }
                    CHECK(single.state() == paired.state());
                    CHECK(single.outputs().bit_speed == paired.outputs().bit_speed);
                    ++checked;
                }
    CHECK(checked == 24);
}
