function(barsim_add_runtime_test name)
  barsim_add_unit_test(${name})
  target_link_libraries(${name} PRIVATE barsim_runtime)
endfunction()

barsim_add_runtime_test(test_convert)
barsim_add_runtime_test(test_peers)
barsim_add_runtime_test(test_topics)
