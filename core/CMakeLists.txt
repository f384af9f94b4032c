# The algorithms: no DDS, no generated IDL types. The folders depend one way:
# model -> control -> analysis -> sim -> scenario -> run; study (stability
# maps) on analysis and scenario.
add_library(barsim_core
  model/attitude_loop.cpp
  model/constraints.cpp
  model/equilibrium.cpp
  model/parameters.cpp
  model/state.cpp
  control/control_law.cpp
  control/controller_design.cpp
  control/gain_design.cpp
  control/integral_equilibrium.cpp
  control/motion_constants.cpp
  control/saturation.cpp
  control/sensor.cpp
  control/vehicle_controller.cpp
  analysis/closed_loop_field.cpp
  analysis/closed_loop_modes.cpp
  analysis/companion_sections.cpp
  analysis/decomposition.cpp
  analysis/eigenvalue_matching.cpp
  analysis/jacobian.cpp
  analysis/loop_states.cpp
  analysis/predicted_blocks.cpp
  analysis/routh.cpp
  analysis/stability_report.cpp
  sim/event_limits.cpp
  sim/physics_check.cpp
  sim/cable_impact.cpp
  sim/cable_lcp.cpp
  sim/plant.cpp
  sim/plant_cables.cpp
  sim/projection.cpp
  sim/timeline.cpp
  scenario/bar_reader.cpp
  scenario/cable_reader.cpp
  scenario/control_reader.cpp
  scenario/scenario.cpp
  scenario/scenario_reader.cpp
  scenario/scenario_spec.cpp
  scenario/scenario_digest.cpp
  scenario/scenario_variation.cpp
  scenario/sensing_reader.cpp
  scenario/setpoint_pose.cpp
  scenario/timeline_reader.cpp
  scenario/toml_reader.cpp
  scenario/verdict_settings.cpp
  run/cable_summary.cpp
  run/closed_loop.cpp
  run/run_outcome.cpp
  run/run_recorder.cpp
  run/run_summary.cpp
  run/trajectory_csv.cpp
  run/verdict.cpp
  study/condition_advice.cpp
  study/stability_map.cpp
  study/timeline_stability.cpp
)
target_include_directories(barsim_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(barsim_core PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus
                                  PRIVATE barsim_warnings)
