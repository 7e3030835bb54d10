// The WobController's instance, compiled once (the model is in wob_model.hpp, the instance in
// table_instance.hpp), and its instantiation token (shared by the binaries and the modelDescription
// generator).
#include "models/wob_controller/wob_model.hpp"

#include <string>

namespace drillstring::fmu {

template class TableInstance<WobModel>;

std::string wob_instantiation_token() {
    return table_instantiation_token(kWobModelIdentifier, wob_variables(), wob_variable_count());
}

}  // namespace drillstring::fmu
