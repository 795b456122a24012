# OpenCV without its CMake package (libopencv-dev would pull every module): the two we draw with.
find_path(OPENCV_INCLUDE_DIR opencv2/imgcodecs.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(OPENCV_CORE opencv_core REQUIRED)
find_library(OPENCV_IMGPROC opencv_imgproc REQUIRED)
find_library(OPENCV_IMGCODECS opencv_imgcodecs REQUIRED)

# Teleop key handling: plain logic, unit-tested without a terminal.
add_library(tritonz_cli_logic STATIC tritonz/teleop_keys.cpp)
target_include_directories(tritonz_cli_logic PUBLIC tritonz)
target_link_libraries(tritonz_cli_logic PUBLIC tritonz_common PRIVATE tritonz_warnings)

add_executable(tritonz
  tritonz/main.cpp tritonz/topic_list.cpp tritonz/topic_info.cpp tritonz/topic_type.cpp tritonz/topic_endpoints.cpp tritonz/topic_echo.cpp tritonz/topic_hz.cpp tritonz/topic_pub.cpp
  tritonz/request_verb.cpp tritonz/arm.cpp tritonz/disarm.cpp tritonz/gripper.cpp tritonz/mode.cpp tritonz/status.cpp tritonz/teleop.cpp
  tritonz/trial_surge.cpp tritonz/trial_plot.cpp)
target_include_directories(tritonz SYSTEM PRIVATE ${OPENCV_INCLUDE_DIR})
target_compile_definitions(tritonz PRIVATE TRITONZ_VERSION="${PROJECT_VERSION}")
target_link_libraries(tritonz PRIVATE tritonz_runtime tritonz_cli_logic
  ${OPENCV_IMGCODECS} ${OPENCV_IMGPROC} ${OPENCV_CORE} tritonz_warnings)

add_executable(tritonz-bench bench/bench_command.cpp)
target_compile_definitions(tritonz-bench PRIVATE TRITONZ_PROPULSION_BIN="$<TARGET_FILE:tritonz-propulsion>"
  TRITONZ_RTPS_CORPUS_DIR="${CMAKE_SOURCE_DIR}/tests/fuzz/corpus")
target_link_libraries(tritonz-bench PRIVATE tritonz_runtime tritonz_warnings)
