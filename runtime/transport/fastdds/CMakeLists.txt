# The middleware interface (runtime/transport/middleware.hpp) on eProsima Fast DDS 2.9
# (Debian: libfastrtps-dev, libfastcdr-dev, fastddsgen): the only library
# that names Fast DDS or the types fastddsgen generates from idl/barsim.idl.
# The types are generated in the build (no generated file is committed) and
# without type objects: Cyclone 0.10 rejects discovery data that carries them.
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(tinyxml2 REQUIRED)
find_program(BARSIM_FASTDDSGEN fastddsgen REQUIRED)

set(types_dir ${CMAKE_CURRENT_BINARY_DIR}/types)
set(types ${types_dir}/barsim.h ${types_dir}/barsim.cxx ${types_dir}/barsimPubSubTypes.h
          ${types_dir}/barsimPubSubTypes.cxx)
add_custom_command(
  OUTPUT ${types}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${types_dir}
  COMMAND ${BARSIM_FASTDDSGEN} -replace -d ${types_dir} ${PROJECT_SOURCE_DIR}/idl/barsim.idl > /dev/null
  DEPENDS ${PROJECT_SOURCE_DIR}/idl/barsim.idl
  COMMENT "fastddsgen idl/barsim.idl")
# Generated code, compiled as it is: no project warnings.
add_library(barsim_fastdds_types STATIC ${types_dir}/barsim.cxx ${types_dir}/barsimPubSubTypes.cxx)
target_include_directories(barsim_fastdds_types SYSTEM PUBLIC ${types_dir})
target_link_libraries(barsim_fastdds_types PUBLIC fastrtps fastcdr)
set_target_properties(barsim_fastdds_types PROPERTIES UNITY_BUILD OFF)

# Fast DDS's WriterProxy::get_thread_id() without a system call (thread_id.cpp), an object of
# its own: in this library, pulled into every program that links it and exported from it (the
# linker options below), and in the bridge kit's library (bridge/CMakeLists.txt), among whose
# dynamic symbols it must be to take the place of libfastrtps's own.
add_library(barsim_fastdds_thread_id OBJECT thread_id.cpp)
target_link_libraries(barsim_fastdds_thread_id PRIVATE fastrtps barsim_warnings)
set_target_properties(barsim_fastdds_thread_id PROPERTIES POSITION_INDEPENDENT_CODE ON UNITY_BUILD OFF)
set(BARSIM_FASTDDS_THREAD_ID _ZNK8eprosima8fastrtps4rtps11WriterProxy13get_thread_idEv
    CACHE INTERNAL "the symbol thread_id.cpp defines")

add_library(barsim_fastdds
  $<TARGET_OBJECTS:barsim_fastdds_thread_id>
  convert.cpp
  entities.cpp
  host_config.cpp
  participant.cpp
  peer_names.cpp
  qos.cpp
  shm_segments.cpp
)
target_include_directories(barsim_fastdds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(barsim_fastdds PUBLIC barsim_core barsim_fastdds_types PRIVATE barsim_warnings tinyxml2::tinyxml2)
target_link_options(barsim_fastdds INTERFACE LINKER:--undefined=${BARSIM_FASTDDS_THREAD_ID}
                    LINKER:--export-dynamic-symbol=${BARSIM_FASTDDS_THREAD_ID})
