# Tests of the Fast DDS implementation of the middleware interface (the only
# tests besides Cyclone's that name a middleware's own parts).
barsim_add_runtime_test(test_peer_names)
target_link_libraries(test_peer_names PRIVATE barsim_fastdds)
barsim_add_runtime_test(test_shm_segments)
target_link_libraries(test_shm_segments PRIVATE barsim_fastdds)
barsim_add_runtime_test(test_fastdds_qos)
target_link_libraries(test_fastdds_qos PRIVATE barsim_fastdds)
barsim_add_runtime_test(test_thread_id)
target_link_libraries(test_thread_id PRIVATE barsim_fastdds ${CMAKE_DL_LIBS})
# Every program with a Fast DDS participant, and the bridge kit's library,
# exports thread_id.cpp's definition, so that libfastrtps's calls take it.
add_test(NAME fastdds_thread_id_exported
         COMMAND sh -c "for f in \"$@\"; do nm -D --defined-only \"$f\" | grep -q ' T ${BARSIM_FASTDDS_THREAD_ID}$' || { echo \"$f does not export ${BARSIM_FASTDDS_THREAD_ID}\"; exit 1; }; done"
                 exports $<TARGET_FILE:barsim-plant> $<TARGET_FILE:barsim-supervisor> $<TARGET_FILE:barsim-recorder>
                 $<TARGET_FILE:barsim> $<TARGET_FILE:barsim_bridge>)
