# Tests of the Fast DDS implementation of the middleware interface (the only
# tests besides Cyclone's that name a middleware's own parts).
barsim_add_runtime_test(test_peer_names)
target_link_libraries(test_peer_names PRIVATE barsim_fastdds)
barsim_add_runtime_test(test_shm_segments)
target_link_libraries(test_shm_segments PRIVATE barsim_fastdds)
