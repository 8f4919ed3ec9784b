# The `sensei` command-line application.
configure_file(src/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/sensei/app/version.hpp @ONLY)

# Header-only helpers every app library shares: the wall clock of stage timings and number
# formatting.
add_library(sensei_app_common INTERFACE)
add_library(sensei::app_common ALIAS sensei_app_common)
target_include_directories(sensei_app_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common/include)

# Capture: the demonstration file format (write, read, repair, replay) and the scripted input
# device. Needs the engine only, so readers of .demo files (the fuzzers, tests) need neither the
# CLI nor SDL2 or libspnav.
add_library(sensei_capture
  capture/src/recording.cpp
  capture/src/input_device.cpp
)
add_library(sensei::capture ALIAS sensei_capture)
target_include_directories(sensei_capture
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/capture/include ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(sensei_capture PUBLIC sensei::engine PRIVATE nlohmann_json::nlohmann_json)

# Live: the window (SDL2), the keyboard, game controllers and 3D mice (libspnav, through
# spacenavd), their input configuration, and the replay viewer. The only app part that links
# SDL2 and libspnav.
add_library(sensei_live
  live/src/input_config.cpp
  live/src/live_view.cpp
  live/src/live_devices.cpp
)
add_library(sensei::live ALIAS sensei_live)
target_include_directories(sensei_live PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/live/include)
target_link_libraries(sensei_live
  PUBLIC sensei::capture sensei::engine_render sensei::app_common
  PRIVATE SDL2::SDL2 PkgConfig::SPNAV nlohmann_json::nlohmann_json)

add_library(sensei_app_lib
  src/assets.cpp
  src/cli.cpp
  src/flag_checks.cpp
  src/scene_commands.cpp
  src/simulate_command.cpp
  src/render_options.cpp
  src/record_replay_commands.cpp
  src/demos_commands.cpp
  src/task_commands.cpp
  src/learn_command.cpp
  src/plan_command.cpp
  src/benchmark_command.cpp
  src/experts.cpp
  src/active_command.cpp
  src/preference_picture.cpp
  src/compare_command.cpp
  src/comparison_views.cpp
  src/truth_evaluation.cpp
  src/experiment_command.cpp
  src/experiment_support.cpp
  src/experiment_tables.cpp
  src/experiment_plots.cpp
  src/experiment_outputs.cpp
  src/generalize_experiment.cpp
  src/active_experiment.cpp
  src/demo_command.cpp
  src/pipeline_stages.cpp
)
target_include_directories(sensei_app_lib
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(sensei_app_lib PRIVATE
  SENSEI_SOURCE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
  SENSEI_INSTALL_ASSETS_RELATIVE="${SENSEI_INSTALL_ASSETS_DIR}")
target_link_libraries(sensei_app_lib PUBLIC sensei::app_common sensei::capture sensei::live sensei::engine sensei::engine_render sensei::learning sensei::planning CLI11::CLI11)
target_link_libraries(sensei_app_lib PRIVATE TBB::tbb)

add_executable(sensei src/main.cpp)
target_link_libraries(sensei PRIVATE sensei_app_lib)
install(TARGETS sensei RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
