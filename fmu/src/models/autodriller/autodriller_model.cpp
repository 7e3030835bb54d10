// The AutoDriller's instance, compiled once (the model is in autodriller_model.hpp, the instance in
// table_instance.hpp), and its instantiation token (shared by the binaries and the modelDescription
// generator).
#include "models/autodriller/autodriller_model.hpp"

#include <string>

namespace drillstring::fmu {

template class TableInstance<AutoDrillerModel>;

std::string autodriller_instantiation_token() {
    return table_instantiation_token(kAutoDrillerModelIdentifier, autodriller_variables(),
                                     autodriller_variable_count());
}

}  // namespace drillstring::fmu
