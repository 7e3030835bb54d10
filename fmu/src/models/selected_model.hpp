// Which model the FMI layer (fmu/src/fmi) is compiled for. The layer is generic over the instance type;
// CMake compiles it once per model with DS_FMU_MODEL_<MODEL> defined:
//   DrillString         → Instance (drillstring/instance.hpp), the string over drillstring::Simulator
//   TopDriveController  → ControllerInstance (topdrive_controller/controller_model.hpp), over
//                         drillstring::Controller
//   WobController       → WobInstance (wob_controller/wob_model.hpp), over drillstring::WobLaw
//   AutoDriller         → AutoDrillerInstance (autodriller/autodriller_model.hpp), over drillstring::AutoDriller
// (the last three: TableInstance, table_driven/table_instance.hpp, the instance of the small table-driven
// models). A new model adds its folder here and one drillstring_add_model(...) in fmu/CMakeLists.txt.
#pragma once
#include <string>

#if defined(DS_FMU_MODEL_TOPDRIVECONTROLLER)
#include "models/topdrive_controller/controller_model.hpp"
namespace drillstring::fmu {
using ModelInstance = ControllerInstance;
inline std::string model_instantiation_token() { return controller_instantiation_token(); }
}  // namespace drillstring::fmu
#elif defined(DS_FMU_MODEL_WOBCONTROLLER)
#include "models/wob_controller/wob_model.hpp"
namespace drillstring::fmu {
using ModelInstance = WobInstance;
inline std::string model_instantiation_token() { return wob_instantiation_token(); }
}  // namespace drillstring::fmu
#elif defined(DS_FMU_MODEL_AUTODRILLER)
#include "models/autodriller/autodriller_model.hpp"
namespace drillstring::fmu {
using ModelInstance = AutoDrillerInstance;
inline std::string model_instantiation_token() { return autodriller_instantiation_token(); }
}  // namespace drillstring::fmu
#elif defined(DS_FMU_MODEL_DRILLSTRING)
#include "models/drillstring/instance.hpp"
namespace drillstring::fmu {
using ModelInstance = Instance;
inline std::string model_instantiation_token() { return instantiation_token(); }
}  // namespace drillstring::fmu
#else
#error "define DS_FMU_MODEL_<MODEL> (fmu/CMakeLists.txt) to choose the model the FMI layer is compiled for"
#endif
