# Tests of the Cyclone implementation of the middleware interface (the only
# tests that name Cyclone or the generated C types).
function(barsim_add_cyclone_test name)
  barsim_add_unit_test(${name})
  target_link_libraries(${name} PRIVATE barsim_cyclone)
endfunction()

barsim_add_cyclone_test(test_convert)
barsim_add_cyclone_test(test_qos)
