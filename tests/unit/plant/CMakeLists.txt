# The plant's logic on a fake transport: every branch of the protocol
# without a middleware or another process.
function(barsim_add_plant_test name)
  barsim_add_unit_test(${name})
  target_link_libraries(${name} PRIVATE barsim_plant_logic)
endfunction()

barsim_add_plant_test(test_plant_commands)
barsim_add_plant_test(test_plant_losses)
barsim_add_plant_test(test_plant_recording)
barsim_add_plant_test(test_plant_end)
