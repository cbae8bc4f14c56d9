# The plant layer: physics, sensors and actuators in physical units. No bytes, no wall clock.
# An OBJECT library so that every model's self-registration object is linked into each executable
# (a static archive would let the linker drop model files nothing references by name).
add_library(hilbench_plant OBJECT
  parameter_schema.cpp
  integrator_settings.cpp
  plant_registry.cpp
  plant_definition.cpp
  integrator.cpp
  cvode_integrator.cpp
  arkode_integrator.cpp
  rk4_integrator.cpp
  plant_simulator.cpp
  parameter_sensitivity.cpp
  sensitivity_plant.cpp
  zoh_run.cpp
  analysis/operating_point_lookup.cpp
  analysis/linearization.cpp
  analysis/analysis_json.cpp
  sensors/as5600.cpp
  sensors/aeroshield_angle.cpp
)
# One file per plant model, found by glob: adding a device's physics is adding plant/models/NAME_model.cpp
# (it registers itself), never editing this list. CONFIGURE_DEPENDS re-globs when a model file is added.
file(GLOB _plant_models CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} models/*_model.cpp)
target_sources(hilbench_plant PRIVATE ${_plant_models})
# Every model file declares its tables under the same names (kStates, kParams, ...), the convention that
# makes models easy to compare: so each model compiles on its own, outside the unity batches.
get_target_property(_plant_sources hilbench_plant SOURCES)
list(FILTER _plant_sources INCLUDE REGEX "^models/.*_model\\.cpp$")
set_source_files_properties(${_plant_sources} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(hilbench_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(hilbench_plant PUBLIC
  hilbench_core hilbench_control_math Eigen3::Eigen SUNDIALS::cvode_shared SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
  SUNDIALS::sunlinsoldense_shared nlohmann_json::nlohmann_json)
