# tritonz_service(NAME LOGIC <lib> LOGIC_SOURCES ... NODE_SOURCES ... [LOGIC_LIBS ...])
# One process of the vehicle: its logic as a plain library with no DDS (unit-tested alone), and
# the executable `tritonz-<NAME>` that wires it to the data space through tritonz_runtime.
function(tritonz_service name)
  cmake_parse_arguments(S "" "LOGIC" "LOGIC_SOURCES;NODE_SOURCES;LOGIC_LIBS" ${ARGN})
  add_library(${S_LOGIC} STATIC ${S_LOGIC_SOURCES})
  target_include_directories(${S_LOGIC} PUBLIC include)
  target_link_libraries(${S_LOGIC} PUBLIC tritonz_common ${S_LOGIC_LIBS} PRIVATE tritonz_warnings)

  add_executable(tritonz-${name} ${S_NODE_SOURCES})
  target_link_libraries(tritonz-${name} PRIVATE ${S_LOGIC} tritonz_runtime tritonz_warnings)
endfunction()
