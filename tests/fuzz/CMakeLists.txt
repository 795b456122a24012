# The libFuzzer targets, built by tests/fuzz/run.sh with clang (libFuzzer is clang's), apart from
# the main g++ build: only the sources under test and the harnesses.
cmake_minimum_required(VERSION 3.22)
project(tritonz_fuzz CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(fastrtps REQUIRED)
find_package(spdlog REQUIRED)
set(COMMON ${CMAKE_CURRENT_SOURCE_DIR}/../../services/common)
set(FUZZ_FLAGS -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)

# The RTPS guard, with a real Fast DDS participant behind it.
add_executable(rtps_guard_fuzz rtps_guard_fuzz.cpp ${COMMON}/src/rtps_guard.cpp ${COMMON}/src/rtps_guard_transport.cpp
  ${COMMON}/src/bring_up_copies.cpp)
target_include_directories(rtps_guard_fuzz PRIVATE ${COMMON}/include)
target_compile_options(rtps_guard_fuzz PRIVATE ${FUZZ_FLAGS})
target_link_options(rtps_guard_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(rtps_guard_fuzz PRIVATE fastrtps spdlog::spdlog)

# The serial frame decoder and message parsers (gateway/PROTOCOL.md): no DDS at all.
add_executable(serial_frame_fuzz serial_frame_fuzz.cpp ${COMMON}/src/serial_frame.cpp ${COMMON}/src/serial_protocol.cpp)
target_include_directories(serial_frame_fuzz PRIVATE ${COMMON}/include)
target_compile_options(serial_frame_fuzz PRIVATE ${FUZZ_FLAGS})
target_link_options(serial_frame_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)

# The MCAP reader (tritonz bag, play): files from anywhere. zstd and zlib from Debian.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(ZLIB REQUIRED)
set(RECORDER ${CMAKE_CURRENT_SOURCE_DIR}/../../services/recorder)
add_executable(mcap_reader_fuzz mcap_reader_fuzz.cpp ${RECORDER}/src/mcap_reader.cpp ${RECORDER}/src/mcap_writer.cpp)
target_include_directories(mcap_reader_fuzz PRIVATE ${RECORDER}/include ${RECORDER}/src)
target_compile_options(mcap_reader_fuzz PRIVATE ${FUZZ_FLAGS})
target_link_options(mcap_reader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(mcap_reader_fuzz PRIVATE PkgConfig::LIBZSTD ZLIB::ZLIB)
