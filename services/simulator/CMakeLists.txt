# The physics as a plain library (no DDS), unit-tested and usable offline.
add_library(tritonz_sim_model STATIC
  src/vehicle_model.cpp src/thruster_model.cpp src/disturbances.cpp src/simulator.cpp)
target_include_directories(tritonz_sim_model PUBLIC include)
target_link_libraries(tritonz_sim_model PUBLIC tritonz_common PRIVATE tritonz_warnings)

add_executable(tritonz-sim src/main.cpp src/simulator_node.cpp)
target_compile_definitions(tritonz-sim PRIVATE TRITONZ_DEPLOY_DIR="${TRITONZ_DEPLOY_DIR}")
target_link_libraries(tritonz-sim PRIVATE tritonz_sim_model tritonz_runtime tritonz_warnings)
