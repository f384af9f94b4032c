barsim_add_unit_test(test_scenario test_scenario_errors.cpp test_scenario_cables.cpp test_scenario_gains.cpp test_scenario_initial.cpp
                     test_scenario_simulation.cpp test_scenario_timeline.cpp test_scenario_believed.cpp
                     test_scenario_air.cpp test_scenario_sensing.cpp)
barsim_add_unit_test(test_toml_reader)
barsim_add_unit_test(test_scenario_digest)
