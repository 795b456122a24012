include(GoogleTest)

# Each test binary gets its own DDS domain so ctest -j runs them without cross-talk.
function(tritonz_test name domain)
  cmake_parse_arguments(T "OWN_MAIN" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock tritonz_warnings)
  if(NOT T_OWN_MAIN)
    target_link_libraries(${name} PRIVATE GTest::gtest_main)
  endif()
  target_compile_definitions(${name} PRIVATE TRITONZ_DEPLOY_DIR="${TRITONZ_DEPLOY_DIR}"
    TRITONZ_BIN_DIR="${CMAKE_BINARY_DIR}" TRITONZ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_test(NAME ${name} COMMAND ${name})
  # "gtest": what the sanitizer pass (tools/test.sh) builds and runs.
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS};gtest" ENVIRONMENT "TRITONZ_DOMAIN=${domain}" TIMEOUT 180)
  set_property(GLOBAL APPEND PROPERTY TRITONZ_GTEST_TARGETS ${name})
endfunction()

tritonz_test(unit_common 10 LABELS unit
  SOURCES unit/config_test.cpp unit/clock_test.cpp unit/frame_test.cpp unit/surge_trial_test.cpp
    unit/rtps_guard_test.cpp unit/serial_frame_test.cpp unit/hedged_call_test.cpp unit/bring_up_copies_test.cpp
  LIBS tritonz_common)
tritonz_test(unit_sim 11 LABELS unit
  SOURCES unit/sim_calibration_test.cpp unit/sim_model_test.cpp unit/sim_sensors_test.cpp unit/sim_navigation_test.cpp
  LIBS tritonz_sim_model)
tritonz_test(unit_propulsion 13 LABELS unit
  SOURCES unit/propulsion_allocation_test.cpp unit/propulsion_controller_test.cpp unit/propulsion_backends_test.cpp
    unit/safety_actions_test.cpp unit/propulsion_run_record_test.cpp
    unit/hold_control_test.cpp
  LIBS tritonz_propulsion)
# The trials' analysis, and the hold gains closing the loop on the simulator's physics.
tritonz_test(unit_hold_trial 23 LABELS unit
  SOURCES unit/hold_trial_test.cpp
  LIBS tritonz_cli_logic tritonz_propulsion tritonz_sim_model)
tritonz_test(unit_manipulation 16 LABELS unit
  SOURCES unit/gripper_controller_test.cpp
  LIBS tritonz_manipulation)
tritonz_test(unit_sensing 17 LABELS unit
  SOURCES unit/sensing_test.cpp unit/navigation_test.cpp
  LIBS tritonz_sensing)
tritonz_test(unit_hardware 15 LABELS unit
  SOURCES unit/pca9685_sharing_test.cpp unit/ms5837_test.cpp unit/bno055_test.cpp
  LIBS tritonz_hardware)
tritonz_test(unit_gateway 18 LABELS unit
  SOURCES unit/gateway_test.cpp
  LIBS tritonz_gateway tritonz_cli_logic)
tritonz_test(unit_video 19 LABELS unit
  SOURCES unit/video_test.cpp
  LIBS tritonz_video)
tritonz_test(unit_teleop 14 LABELS unit
  SOURCES unit/teleop_keys_test.cpp unit/gamepad_test.cpp unit/gamepad_sdl_test.cpp
  LIBS tritonz_cli_logic tritonz_gamepad_sdl)
tritonz_test(unit_topside_config 28 LABELS unit
  SOURCES unit/topside_config_test.cpp
  LIBS tritonz_cli_logic tritonz_runtime)
tritonz_test(unit_web_access 29 LABELS unit
  SOURCES unit/web_access_test.cpp
  LIBS tritonz_cli_logic)
tritonz_test(unit_doctor 51 LABELS unit
  SOURCES unit/doctor_test.cpp
  LIBS tritonz_doctor tritonz_cli_logic)
tritonz_test(unit_codec 12 LABELS unit
  SOURCES unit/message_codec_test.cpp unit/idl_contract_test.cpp
  LIBS tritonz_runtime)
tritonz_test(unit_recording 24 LABELS unit
  SOURCES unit/mcap_test.cpp
  LIBS tritonz_recording tritonz_runtime)
tritonz_test(unit_systemd 22 LABELS unit
  SOURCES unit/systemd_notify_test.cpp
  LIBS tritonz_runtime)
tritonz_test(functional_dds 20 LABELS functional
  SOURCES functional/roundtrip_test.cpp functional/qos_profiles_test.cpp functional/ownership_failover_test.cpp
          functional/pilot_request_test.cpp functional/reader_deletion_test.cpp
  LIBS tritonz_runtime)
# Own main: the binary re-runs itself as the child that gets killed.
tritonz_test(functional_health 21 OWN_MAIN LABELS functional
  SOURCES functional/health_liveliness_test.cpp
  LIBS tritonz_runtime)

# The test binaries alone, without the services and tools: `cmake --build DIR --target gtests`.
get_property(_gtests GLOBAL PROPERTY TRITONZ_GTEST_TARGETS)
add_custom_target(gtests)
add_dependencies(gtests ${_gtests})

add_test(NAME system_sim_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/sim_cli_test.sh
  ${CMAKE_BINARY_DIR} ${TRITONZ_DEPLOY_DIR})
set_tests_properties(system_sim_cli PROPERTIES LABELS system ENVIRONMENT "TRITONZ_DOMAIN=30" TIMEOUT 180)

add_test(NAME system_propulsion_loop COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/propulsion_loop_test.sh
  ${CMAKE_BINARY_DIR} ${TRITONZ_DEPLOY_DIR})
set_tests_properties(system_propulsion_loop PROPERTIES LABELS system ENVIRONMENT "TRITONZ_DOMAIN=31" TIMEOUT 180)

add_test(NAME system_safety_actions COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/safety_actions_test.sh
  ${CMAKE_BINARY_DIR} ${TRITONZ_DEPLOY_DIR})
set_tests_properties(system_safety_actions PROPERTIES LABELS system ENVIRONMENT "TRITONZ_DOMAIN=37" TIMEOUT 180)

add_test(NAME system_hold_trial COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/hold_trial_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(system_hold_trial PROPERTIES LABELS system ENVIRONMENT "TRITONZ_DOMAIN=44" TIMEOUT 300)

add_test(NAME system_gateway COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/gateway_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(system_gateway PROPERTIES LABELS system ENVIRONMENT "TRITONZ_DOMAIN=38" TIMEOUT 180)

add_test(NAME system_video_web COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/video_web_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(system_video_web PROPERTIES LABELS system ENVIRONMENT "TRITONZ_DOMAIN=42" TIMEOUT 180)

# Issue 25: tritonz record, bag, play and tritonz-recorder against the demo stack.
# Issue 29, part 5: the web page beyond localhost, behind the pilot token; HTTPS.
add_test(NAME system_web_token COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/web_token_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(system_web_token PROPERTIES LABELS system ENVIRONMENT "TRITONZ_DOMAIN=50" TIMEOUT 180)

add_test(NAME system_recording COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/recording_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(system_recording PROPERTIES LABELS system ENVIRONMENT "TRITONZ_DOMAIN=25" TIMEOUT 240)

# Domain 27: a gamepad (SDL's virtual pad) in teleop, and a scripted one on the web page.
add_test(NAME system_gamepad COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/gamepad_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(system_gamepad PROPERTIES LABELS system ENVIRONMENT "TRITONZ_DOMAIN=27" TIMEOUT 180)

add_test(NAME system_mcu COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/mcu_test.sh ${CMAKE_BINARY_DIR} ${TRITONZ_DEPLOY_DIR})
set_tests_properties(system_mcu PROPERTIES LABELS system ENVIRONMENT "TRITONZ_DOMAIN=39" TIMEOUT 180)

add_test(NAME system_frozen_peers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/frozen_peers_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(system_frozen_peers PROPERTIES LABELS system ENVIRONMENT "TRITONZ_DOMAIN=41" TIMEOUT 180)

add_test(NAME system_duplicate_service COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/duplicate_service_test.sh
  ${CMAKE_BINARY_DIR})
set_tests_properties(system_duplicate_service PROPERTIES LABELS system ENVIRONMENT "TRITONZ_DOMAIN=33" TIMEOUT 120)

add_test(NAME system_fatal_neutral COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/fatal_neutral_test.sh
  ${CMAKE_BINARY_DIR} ${TRITONZ_DEPLOY_DIR})
set_tests_properties(system_fatal_neutral PROPERTIES LABELS system ENVIRONMENT "TRITONZ_DOMAIN=36" TIMEOUT 120)

add_test(NAME unit_bash_completion COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/completion_test.sh
  $<TARGET_FILE:tritonz> ${CMAKE_SOURCE_DIR}/deploy/bash-completion/tritonz)
set_tests_properties(unit_bash_completion PROPERTIES LABELS unit TIMEOUT 60)

# Issue 29, part 4: what each kind of machine installs; --runtime covers what the binaries link.
add_test(NAME unit_install_deps COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/install_deps_test.sh
  ${CMAKE_SOURCE_DIR}/tools/install-deps.sh $<TARGET_FILE:tritonz> $<TARGET_FILE:tritonz-imaging> $<TARGET_FILE:tritonz-gamepad>
  $<TARGET_FILE:tritonz-propulsion> $<TARGET_FILE:tritonz-manipulation> $<TARGET_FILE:tritonz-sensing> $<TARGET_FILE:tritonz-video>
  $<TARGET_FILE:tritonz-gateway> $<TARGET_FILE:tritonz-sim> $<TARGET_FILE:tritonz-recorder>)
set_tests_properties(unit_install_deps PROPERTIES LABELS unit TIMEOUT 60)

# Issue 29, part 2: tritonz doctor on this machine's real (absent) devices.
add_test(NAME unit_doctor_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/doctor_test.sh
  $<TARGET_FILE:tritonz> ${CMAKE_SOURCE_DIR}/deploy)
set_tests_properties(unit_doctor_cli PROPERTIES LABELS unit TIMEOUT 60)

# Issue 29, part 1: README's sh blocks run as a reader runs them (the demo among them).
add_test(NAME system_readme COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/readme_test.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(system_readme PROPERTIES LABELS system ENVIRONMENT "TRITONZ_DOMAIN=52" TIMEOUT 300 SKIP_RETURN_CODE 77)

# Issue 23, items 10-12: usage errors and the commonest failures' sentences.
add_test(NAME unit_cli_usage COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/cli_usage_test.sh
  ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}/deploy)
set_tests_properties(unit_cli_usage PROPERTIES LABELS unit ENVIRONMENT "TRITONZ_DOMAIN=49" TIMEOUT 60)

add_test(NAME system_firewall COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/firewall_test.sh
  ${CMAKE_SOURCE_DIR}/deploy/firewall/tritonz.nft)
set_tests_properties(system_firewall PROPERTIES LABELS system TIMEOUT 60)

# Issue 13: pilot tools an hour off the vehicle's clock, and the vehicle's clock stepped by days.
add_test(NAME system_clock COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/clock_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(system_clock PROPERTIES LABELS system ENVIRONMENT "TRITONZ_DOMAIN=45" TIMEOUT 180)
# Issue 13: the stack over two network namespaces at 20 % loss (own domain 7 inside the namespaces).
# Its gaps and ages are timings; their limits hold beside two CPU hogs, so it runs beside others.
add_test(NAME system_tether COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/tether_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(system_tether PROPERTIES LABELS system TIMEOUT 240)

# Issue 10: restarts outside systemd (tools/supervise.sh, the demo's launcher) and a thaw after SIGSTOP.
add_test(NAME system_restart COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/restart_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(system_restart PROPERTIES LABELS system ENVIRONMENT "TRITONZ_DOMAIN=46" TIMEOUT 180)

# Issue 10: DDS Security from `tritonz keys`: outsiders and wrong permissions refused, bad dates fail at start.
add_test(NAME system_security COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/security_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(system_security PROPERTIES LABELS system ENVIRONMENT "TRITONZ_DOMAIN=47" TIMEOUT 180)

# Issue 10: the Debian package into a clean Debian 12 root (debootstrap), its units verified, then
# booted under systemd in namespaces of its own: kill -9 and SIGSTOP of services while flying.
# It downloads ~200 MB and runs the whole stack in namespaces of its own, so it runs beside others.
add_test(NAME system_package COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/package_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(system_package PROPERTIES LABELS system TIMEOUT 600)

# Throws mutated RTPS datagrams at running services (the guard's system test).
add_executable(tritonz-rtps-flood system/rtps_flood.cpp)
target_link_libraries(tritonz-rtps-flood PRIVATE CLI11::CLI11 tritonz_warnings)
add_test(NAME system_rtps_flood COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/rtps_flood_test.sh
  ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus)
set_tests_properties(system_rtps_flood PROPERTIES LABELS system ENVIRONMENT "TRITONZ_DOMAIN=34" TIMEOUT 120)

# The libFuzzer targets (tests/fuzz, built with clang by tests/fuzz/run.sh into build/fuzz), run for a
# bounded time when clang++ is installed (tools/install-deps.sh installs it); -DTRITONZ_FUZZ=OFF skips them.
find_program(TRITONZ_CLANGXX clang++)
if(TRITONZ_CLANGXX)
  set(_fuzz_default ON)
else()
  set(_fuzz_default OFF)
endif()
option(TRITONZ_FUZZ "Run the libFuzzer targets in the test suite (needs clang++)" ${_fuzz_default})
if(TRITONZ_FUZZ)
  # The RTPS guard under libFuzzer, Fast DDS behind it, 60 s from the recorded corpus (clang build).
  add_test(NAME fuzz_rtps_guard COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run.sh ${CMAKE_BINARY_DIR} 60 rtps_guard_fuzz)
  # One core at 100 % for a minute: the system tests' windows hold beside two such hogs.
  set_tests_properties(fuzz_rtps_guard PROPERTIES LABELS fuzz ENVIRONMENT "TRITONZ_DOMAIN=35" TIMEOUT 300)
  # The serial frame decoder (radio and I/O board links), 30 s from PROTOCOL.md's worked examples.
  add_test(NAME fuzz_serial_frame COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run.sh ${CMAKE_BINARY_DIR} 30 serial_frame_fuzz)
  set_tests_properties(fuzz_serial_frame PROPERTIES LABELS fuzz TIMEOUT 300)
  # The MCAP reader (issue 25), 30 s from unit_recording's sample files.
  add_test(NAME fuzz_mcap_reader COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run.sh ${CMAKE_BINARY_DIR} 30 mcap_reader_fuzz)
  set_tests_properties(fuzz_mcap_reader PROPERTIES LABELS fuzz TIMEOUT 300)
endif()

# The benchmark runs end to end (figures are read from its output, not asserted here: exit 3
# means it ran but this machine missed a target, which is a finding, not a broken build).
add_test(NAME bench_smoke COMMAND bash -c "\"$0\" command --samples 100 --startups 2; rc=$?; test $rc -eq 0 -o $rc -eq 3"
  $<TARGET_FILE:tritonz-bench>)
set_tests_properties(bench_smoke PROPERTIES LABELS bench ENVIRONMENT "TRITONZ_DOMAIN=32" TIMEOUT 120)
add_test(NAME bench_gateway_smoke COMMAND bash -c "\"$0\" gateway --samples 50; rc=$?; test $rc -eq 0 -o $rc -eq 3"
  $<TARGET_FILE:tritonz-bench>)
set_tests_properties(bench_gateway_smoke PROPERTIES LABELS bench ENVIRONMENT "TRITONZ_DOMAIN=40" TIMEOUT 120)
add_test(NAME bench_video_smoke COMMAND bash -c "\"$0\" video --seconds 2 --samples 50; rc=$?; test $rc -eq 0 -o $rc -eq 3"
  $<TARGET_FILE:tritonz-bench>)
# Serial: two video services and a browser at once would load whatever ran beside it. "idle": it
# measures only on idle CPUs (tritonz-video runs at SCHED_IDLE), so tools/test.sh runs it alone
# after the sanitizer build, which compiles beside the other tests.
set_tests_properties(bench_video_smoke PROPERTIES LABELS "bench;idle" ENVIRONMENT "TRITONZ_DOMAIN=43" TIMEOUT 180 RUN_SERIAL TRUE)
# The recorder beside the demo stack (issue 25): serial and idle for the video's reason.
add_test(NAME bench_recorder_smoke COMMAND bash -c "\"$0\" recorder --seconds 3 --samples 50; rc=$?; test $rc -eq 0 -o $rc -eq 3"
  $<TARGET_FILE:tritonz-bench>)
set_tests_properties(bench_recorder_smoke PROPERTIES LABELS "bench;idle" ENVIRONMENT "TRITONZ_DOMAIN=26" TIMEOUT 180 RUN_SERIAL TRUE)

add_test(NAME bench_secure_smoke COMMAND bash -c "\"$0\" secure --samples 50; rc=$?; test $rc -eq 0 -o $rc -eq 3"
  $<TARGET_FILE:tritonz-bench>)
set_tests_properties(bench_secure_smoke PROPERTIES LABELS bench ENVIRONMENT "TRITONZ_DOMAIN=48" TIMEOUT 120)

# A second, strict IDL 4 compiler (Cyclone DDS's idlc): what another vendor's toolchain would
# reject, e.g. a member named like its struct in another case, fails here, not in the field.
find_program(IDLC idlc REQUIRED)
add_test(NAME unit_idl_strict COMMAND bash -c
  "out=$(mktemp -d) && for f in \"$0\"/*.idl; do \"$1\" -x final -o \"$out\" -I \"$0\" \"$f\" || exit 1; done; rm -rf \"$out\"; echo \"idlc accepts every file\""
  ${CMAKE_SOURCE_DIR}/idl ${IDLC})
set_tests_properties(unit_idl_strict PROPERTIES LABELS unit)

# A clean clone has no ctest timing history: the longest tests (seconds measured on a 2-core
# machine) start first, so -j2 does not end with one long test running alone.
foreach(_cost IN ITEMS system_package:150 system_hold_trial:130 system_tether:85 fuzz_rtps_guard:80 system_video_web:55
    system_gateway:52 system_propulsion_loop:52 system_safety_actions:43
    fuzz_serial_frame:34 system_security:31)
  string(REPLACE ":" ";" _cost "${_cost}")
  list(GET _cost 0 _name)
  list(GET _cost 1 _seconds)
  if(TEST ${_name})
    set_tests_properties(${_name} PROPERTIES COST ${_seconds})
  endif()
endforeach()
