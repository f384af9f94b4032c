function(barsim_add_recorder_test name)
  barsim_add_unit_test(${name})
  target_link_libraries(${name} PRIVATE barsim_recorder_logic)
endfunction()

barsim_add_recorder_test(test_recorder_logic)
