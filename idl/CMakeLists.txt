# The one generated type library for every topic (idlc, C language binding).
# idlc_generate gives an INTERFACE target whose sources would be compiled into
# each consumer; barsim_msg compiles them once.
idlc_generate(TARGET barsim_idl_sources FILES barsim.idl DEFAULT_EXTENSIBILITY final
              WARNINGS no-implicit-extensibility)
add_library(barsim_msg STATIC)
target_link_libraries(barsim_msg PRIVATE barsim_idl_sources PUBLIC CycloneDDS::ddsc)
target_include_directories(barsim_msg PUBLIC ${PROJECT_BINARY_DIR})
