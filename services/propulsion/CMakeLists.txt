# Allocation, arming, failsafe and output backends: plain C++ with no DDS, unit-tested alone.
add_library(tritonz_propulsion STATIC
  src/thruster_allocator.cpp src/pwm_mapping.cpp src/propulsion_controller.cpp src/pwm_output.cpp)
target_include_directories(tritonz_propulsion PUBLIC include)
target_link_libraries(tritonz_propulsion PUBLIC tritonz_common PRIVATE tritonz_warnings)

add_executable(tritonz-propulsion src/main.cpp src/propulsion_node.cpp)
target_compile_definitions(tritonz-propulsion PRIVATE TRITONZ_DEPLOY_DIR="${TRITONZ_DEPLOY_DIR}")
target_link_libraries(tritonz-propulsion PRIVATE tritonz_propulsion tritonz_runtime tritonz_warnings)
