// Inputs and outputs of the simulator: plain value types. Inputs are held constant over a step
// (zero-order hold, as in co-simulation); outputs are read after a step.
#pragma once

namespace drillstring {

struct Inputs {
    double motor_torque = 0.0;   // N·m, topdrive.motor_torque (mode 0)
    double speed_command = 0.0;  // rad/s, topdrive.speed_command (modes 1, 2)
    double weight_on_bit = 0.0;  // N, bit.weight_on_bit (bit.model 1)
};

// Throws ParameterError for NaN/infinite inputs or a negative weight on bit.
void validate(const Inputs& in);

struct Outputs {
    double topdrive_speed = 0.0;   // rad/s
    double topdrive_torque = 0.0;  // N·m, string torque at the top (torque sub)
    double bit_speed = 0.0;        // rad/s
    double bit_torque = 0.0;       // N·m, torque from the rock on the bit
    double topdrive_angle = 0.0;   // rad
    double bit_angle = 0.0;        // rad
    double string_twist = 0.0;     // rad, topdrive.angle − bit.angle
    double side_friction_torque = 0.0;  // N·m, total side friction torque on the string
    double string_stuck_fraction = 0.0;  // 1, fraction of nodes stuck (ω = 0)
    double bit_stuck = 0.0;        // 1 when the bit is stuck, else 0
    double string_energy = 0.0;    // J, wave energy + lumped kinetic energies
};

}  // namespace drillstring
