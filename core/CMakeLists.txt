# The algorithms: no DDS, no generated IDL types.
add_library(barsim_core
  model/attitude_loop.cpp
  model/constraints.cpp
  model/equilibrium.cpp
  model/parameters.cpp
  model/state.cpp
  control/control_law.cpp
  control/gain_design.cpp
  control/motion_constants.cpp
  control/saturation.cpp
  control/vehicle_controller.cpp
  analysis/closed_loop_field.cpp
  analysis/decomposition.cpp
  analysis/eigenvalue_matching.cpp
  analysis/jacobian.cpp
  analysis/predicted_blocks.cpp
  analysis/routh.cpp
  analysis/stability_report.cpp
  scenario/scenario.cpp
  scenario/toml_reader.cpp
  sim/closed_loop.cpp
  sim/event_limits.cpp
  sim/physics_check.cpp
  sim/plant.cpp
  sim/projection.cpp
  sim/run_recorder.cpp
  sim/run_summary.cpp
  sim/timeline.cpp
  sim/trajectory_csv.cpp
)
target_include_directories(barsim_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(barsim_core PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus
                                  PRIVATE barsim_warnings)
