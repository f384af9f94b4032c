# tools/mcap: the MCAP export's geometry and byte layout (the file as a whole
# is read back by independent readers in tests/integration/test_mcap.py).
foreach(name test_cable_curve test_mcap_writer test_cdr_writer)
  barsim_add_unit_test(${name})
  target_link_libraries(${name} PRIVATE barsim_mcap)
endforeach()
