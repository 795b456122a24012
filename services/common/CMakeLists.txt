# tritonz_common: plain C++ with no DDS (config, clock, logging, signals, frame), for logic libraries.
add_library(tritonz_common STATIC
  src/config.cpp src/clock.cpp src/logging.cpp src/shutdown.cpp src/process_stats.cpp src/frame.cpp src/surge_trial.cpp
  src/fatal.cpp src/yaml_strict.cpp src/rtps_guard.cpp src/bring_up_copies.cpp src/battery_curve.cpp src/serial_frame.cpp src/serial_protocol.cpp
  src/clock_offset.cpp src/link_quality.cpp)
target_include_directories(tritonz_common PUBLIC include)
target_link_libraries(tritonz_common
  PUBLIC yaml-cpp spdlog::spdlog Eigen3::Eigen Threads::Threads
  PRIVATE tritonz_warnings)

# tritonz_runtime: the DDS side every process links (participant, typed writers/readers, health).
add_library(tritonz_runtime STATIC src/participant.cpp src/health.cpp src/topic_registry.cpp src/discovery.cpp
  src/service_main.cpp src/pilot_client.cpp src/rtps_guard_transport.cpp src/systemd_notifier.cpp
  src/shipped_files.cpp src/security.cpp src/cli_options.cpp)
target_include_directories(tritonz_runtime PUBLIC include)
target_compile_definitions(tritonz_runtime PRIVATE TRITONZ_DEPLOY_DIR="${TRITONZ_DEPLOY_DIR}")
# tinyxml2 is the XML parser Fast DDS itself uses (libfastrtps-dev depends on it); we ask it why a
# profiles file does not parse, which Fast DDS only reports as "Error opening".
find_library(TINYXML2 tinyxml2 REQUIRED)
# libsystemd for sd_notify: readiness and the watchdog under the units in deploy/systemd.
find_package(PkgConfig REQUIRED)
# OpenSSL (Debian's, as Fast DDS's security plugins use): the identity certificate's dates, checked at start.
find_package(OpenSSL REQUIRED)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
target_link_libraries(tritonz_runtime
  PUBLIC tritonz_common tritonz_msgs CLI11::CLI11
  PRIVATE ${TINYXML2} PkgConfig::LIBSYSTEMD OpenSSL::Crypto tritonz_warnings)
