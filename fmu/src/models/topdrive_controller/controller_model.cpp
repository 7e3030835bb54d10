// The TopDriveController's instance, compiled once (the model is in controller_model.hpp, the instance in
// table_instance.hpp), and its instantiation token (shared by the binaries and the modelDescription
// generator).
#include "models/topdrive_controller/controller_model.hpp"

#include <string>

namespace drillstring::fmu {

template class TableInstance<ControllerModel>;

std::string controller_instantiation_token() {
    return table_instantiation_token(kControllerModelIdentifier, controller_variables(), controller_variable_count());
}

}  // namespace drillstring::fmu
