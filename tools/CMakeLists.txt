add_subdirectory(browser)

# Teleop key handling: plain logic, unit-tested without a terminal.
add_library(tritonz_cli_logic STATIC tritonz/hold_trial.cpp tritonz/teleop_keys.cpp tritonz/teleop_screen.cpp tritonz/handheld_script.cpp tritonz/mcu_board.cpp tritonz/keys_maker.cpp
  tritonz/gamepad_mapping.cpp tritonz/gamepad_pilot.cpp tritonz/topside_config.cpp tritonz/web_access.cpp)
target_include_directories(tritonz_cli_logic PUBLIC tritonz)
find_package(OpenSSL REQUIRED)
target_link_libraries(tritonz_cli_logic PUBLIC tritonz_common tritonz_gateway PRIVATE tritonz_runtime OpenSSL::Crypto tritonz_warnings)

# `tritonz doctor`: the services' own config loaders, asked about the devices they name.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GPIOD REQUIRED IMPORTED_TARGET libgpiod)
add_library(tritonz_doctor STATIC tritonz/doctor_checks.cpp tritonz/doctor_probe_linux.cpp)
target_include_directories(tritonz_doctor PUBLIC tritonz)
target_link_libraries(tritonz_doctor PUBLIC tritonz_runtime PRIVATE tritonz_propulsion tritonz_manipulation tritonz_sensing
  PkgConfig::GPIOD tritonz_warnings)

# The web page's files, built in: the binary serves them with nothing read from disk.
set(WEB_FILES index.html app.js style.css)
list(TRANSFORM WEB_FILES PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/tritonz/web/" OUTPUT_VARIABLE WEB_PATHS)
list(JOIN WEB_FILES "," WEB_FILES_ARG)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/tritonz/web
          -DFILES=${WEB_FILES_ARG} -P ${CMAKE_SOURCE_DIR}/cmake/EmbedFiles.cmake
  DEPENDS ${WEB_PATHS} ${CMAKE_SOURCE_DIR}/cmake/EmbedFiles.cmake VERBATIM)

# Debian builds cpp-httplib as a library: the header declares, libcpp-httplib defines, and its
# pkg-config file carries the feature macros (HTTPS among them) the library was built with.
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# The CLI is two executables (see tritonz/cli_main.hpp): `tritonz`, which links no OpenCV and so
# starts in a few milliseconds, and `tritonz-imaging` with the verbs that draw or decode pictures.
add_library(tritonz_cli_shell STATIC tritonz/cli_main.cpp tritonz/video_receiver.cpp tritonz/teleop_session.cpp)
target_compile_definitions(tritonz_cli_shell PRIVATE TRITONZ_VERSION="${PROJECT_VERSION}")
target_include_directories(tritonz_cli_shell PUBLIC tritonz)
target_link_libraries(tritonz_cli_shell PUBLIC tritonz_runtime tritonz_video_feedback tritonz_cli_logic PRIVATE tritonz_warnings)

add_executable(tritonz
  tritonz/main.cpp tritonz/imaging_noun.cpp tritonz/topic_list.cpp tritonz/topic_info.cpp tritonz/topic_type.cpp tritonz/topic_endpoints.cpp tritonz/topic_echo.cpp tritonz/topic_hz.cpp tritonz/topic_pub.cpp
  tritonz/request_verb.cpp tritonz/arm.cpp tritonz/disarm.cpp tritonz/gripper.cpp tritonz/mode.cpp tritonz/status.cpp tritonz/vehicle_snapshot.cpp tritonz/teleop.cpp
  tritonz/handheld.cpp tritonz/mcu_emulator.cpp tritonz/web.cpp tritonz/keys.cpp tritonz/record.cpp tritonz/play.cpp tritonz/config_show.cpp tritonz/doctor.cpp ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
target_link_libraries(tritonz PRIVATE tritonz_cli_shell tritonz_cli_logic tritonz_doctor tritonz_hardware tritonz_recorder_capture PkgConfig::CPP_HTTPLIB OpenSSL::SSL tritonz_warnings)

add_executable(tritonz-imaging tritonz/imaging_main.cpp tritonz/trial_surge.cpp tritonz/trial_hold.cpp tritonz/trial_support.cpp tritonz/trial_plot.cpp tritonz/video_save.cpp tritonz/video_view.cpp
  tritonz/bag_info.cpp tritonz/bag_export.cpp tritonz/bag_plot.cpp tritonz/bag_repair.cpp)
target_link_libraries(tritonz-imaging PRIVATE tritonz_cli_shell tritonz_cli_logic tritonz_recording tritonz::opencv_videoio tritonz::opencv_highgui
  tritonz::opencv_imgcodecs tritonz::opencv_imgproc tritonz::opencv_core tritonz_warnings)
# `tritonz teleop --gamepad`: SDL2's GameController API, in an executable of its own (SDL and the
# fifty libraries it loads stay out of every other `tritonz` call).
find_package(SDL2 REQUIRED)
add_library(tritonz_gamepad_sdl STATIC tritonz/gamepad_sdl.cpp)
target_include_directories(tritonz_gamepad_sdl PUBLIC tritonz)
target_link_libraries(tritonz_gamepad_sdl PUBLIC tritonz_cli_logic SDL2::SDL2 PRIVATE tritonz_warnings)
add_executable(tritonz-gamepad tritonz/gamepad_main.cpp)
target_link_libraries(tritonz-gamepad PRIVATE tritonz_cli_shell tritonz_gamepad_sdl tritonz_warnings)
# `tritonz trial`, `video`, `bag` and `teleop --gamepad` run them: building the CLI builds all.
add_dependencies(tritonz tritonz-imaging tritonz-gamepad)

add_executable(tritonz-bench bench/bench_command.cpp bench/bench_support.cpp bench/bench_gateway.cpp bench/bench_video.cpp bench/bench_tether.cpp bench/bench_secure.cpp
  bench/bench_recorder.cpp)
target_compile_definitions(tritonz-bench PRIVATE TRITONZ_PROPULSION_BIN="$<TARGET_FILE:tritonz-propulsion>"
  TRITONZ_RECORDER_BIN="$<TARGET_FILE:tritonz-recorder>" TRITONZ_SENSING_BIN="$<TARGET_FILE:tritonz-sensing>"
  TRITONZ_SIM_BIN="$<TARGET_FILE:tritonz-sim>"
  TRITONZ_GATEWAY_BIN="$<TARGET_FILE:tritonz-gateway>" TRITONZ_VIDEO_BIN="$<TARGET_FILE:tritonz-video>"
  TRITONZ_CLI_BIN="$<TARGET_FILE:tritonz>" TRITONZ_DEPLOY_DIR="${TRITONZ_DEPLOY_DIR}"
  TRITONZ_RTPS_CORPUS_DIR="${CMAKE_SOURCE_DIR}/tests/fuzz/corpus")
target_link_libraries(tritonz-bench PRIVATE tritonz_cli_shell tritonz_hardware tritonz_video tritonz_cdp tritonz_cli_logic tritonz_recording tritonz_warnings)
