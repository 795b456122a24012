# The dive recorder: MCAP files of the data space (tritonz record, tritonz-recorder, tritonz play
# and bag read them back). Logic without DDS in tritonz_recording; the capture of serialized
# samples from DDS in tritonz_recorder_capture, which the CLI links too.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(ZLIB REQUIRED)

set(idl_names ${TRITONZ_IDL_FILES})
list(JOIN idl_names "," idl_names_arg)
set(idl_paths ${TRITONZ_IDL_FILES})
list(TRANSFORM idl_paths PREPEND "${CMAKE_SOURCE_DIR}/idl/")
list(TRANSFORM idl_paths APPEND ".idl")
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/idl_schemas.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/idl_schemas.cpp -DDIR=${CMAKE_SOURCE_DIR}/idl
          -DFILES=${idl_names_arg} -P ${CMAKE_SOURCE_DIR}/cmake/IdlSchemas.cmake
  DEPENDS ${idl_paths} ${CMAKE_SOURCE_DIR}/cmake/IdlSchemas.cmake VERBATIM)

tritonz_service(recorder LOGIC tritonz_recording
  LOGIC_SOURCES src/mcap_writer.cpp src/mcap_reader.cpp src/dive_recorder.cpp src/dive_directory.cpp
                ${CMAKE_CURRENT_BINARY_DIR}/idl_schemas.cpp
  LOGIC_LIBS PkgConfig::LIBZSTD ZLIB::ZLIB
  NODE_SOURCES src/main.cpp src/recorder_node.cpp)

add_library(tritonz_recorder_capture STATIC src/topic_capture.cpp)
target_include_directories(tritonz_recorder_capture PUBLIC include)
target_link_libraries(tritonz_recorder_capture PUBLIC tritonz_recording tritonz_runtime PRIVATE tritonz_warnings)
target_link_libraries(tritonz-recorder PRIVATE tritonz_recorder_capture)
