# The libFuzzer target, built by tests/fuzz/run.sh with clang (libFuzzer is clang's), apart from
# the main g++ build: only the guard's two sources and the harness, against Debian's Fast DDS.
cmake_minimum_required(VERSION 3.22)
project(tritonz_fuzz CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(fastrtps REQUIRED)
find_package(spdlog REQUIRED)
set(COMMON ${CMAKE_CURRENT_SOURCE_DIR}/../../services/common)
add_executable(rtps_guard_fuzz rtps_guard_fuzz.cpp ${COMMON}/src/rtps_guard.cpp ${COMMON}/src/rtps_guard_transport.cpp)
target_include_directories(rtps_guard_fuzz PRIVATE ${COMMON}/include)
target_compile_options(rtps_guard_fuzz PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_link_options(rtps_guard_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(rtps_guard_fuzz PRIVATE fastrtps spdlog::spdlog)
