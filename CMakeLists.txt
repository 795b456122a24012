cmake_minimum_required(VERSION 3.22)
project(tritonz VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TRITONZ_BUILD_TESTS "Build the test suites" ON)
# AddressSanitizer + UndefinedBehaviorSanitizer over everything we compile (Fast DDS itself is
# Debian's, uninstrumented). tools/test.sh --sanitize builds this into build-asan/.
option(TRITONZ_SANITIZE "Build with ASan and UBSan" OFF)
if(TRITONZ_SANITIZE)
  # -O1 -g1 after the build type's -O2 -g: AddressSanitizer's advice, with line tables for its
  # reports; it compiles in about 60 % of the time (participant.cpp 15 s instead of 23 s).
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -O1 -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# Warnings apply to our own code only; fastddsgen's output is not ours to fix.
add_library(tritonz_warnings INTERFACE)
target_compile_options(tritonz_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(TritonzService)
include(TritonzOpenCV)

# Where processes find the shipped profiles and configs when nothing else is given.
set(TRITONZ_DEPLOY_DIR "${CMAKE_CURRENT_SOURCE_DIR}/deploy")

add_subdirectory(idl)
add_subdirectory(services/common)
add_subdirectory(services/hardware)
add_subdirectory(services/simulator)
add_subdirectory(services/propulsion)
add_subdirectory(services/manipulation)
add_subdirectory(services/sensing)
add_subdirectory(services/video)
add_subdirectory(gateway)
add_subdirectory(services/recorder)
add_subdirectory(tools)

if(TRITONZ_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
include(TritonzPackage)
