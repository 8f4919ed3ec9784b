# The `sensei` command-line application.
configure_file(common/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/sensei/app/version.hpp @ONLY)

# Helpers every app library shares: exit codes, the wall clock of stage timings, number
# formatting (headers only) and the bundled assets. Needs the engine only.
add_library(sensei_app_common common/src/assets.cpp)
add_library(sensei::app_common ALIAS sensei_app_common)
target_include_directories(sensei_app_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common/include)
target_compile_definitions(sensei_app_common PRIVATE
  SENSEI_SOURCE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
  SENSEI_INSTALL_ASSETS_RELATIVE="${SENSEI_INSTALL_ASSETS_DIR}")
target_link_libraries(sensei_app_common PUBLIC sensei::engine)

# Pictures and pages every app part that draws shares (headers beside app_common's): frame
# sizes and atomic PNG writes, PLplot plots, report.md to report.html.
add_library(sensei_app_pictures common/src/html_report.cpp common/src/plot.cpp
  common/src/render_options.cpp)
add_library(sensei::app_pictures ALIAS sensei_app_pictures)
target_link_libraries(sensei_app_pictures PUBLIC sensei::app_common sensei::engine_render
  PRIVATE PkgConfig::CMARK PkgConfig::PLPLOT)

# Capture: the demonstration file format (write, read, repair, replay) and the scripted input
# device, in two libraries. sensei::capture_files reads recordings and input scripts and needs the
# scene model only (the fuzz build compiles just it); sensei::capture adds recording, repair and
# replay, which run the simulation. Neither needs the CLI, SDL2 or libspnav.
add_library(sensei_capture_files
  capture/src/recording_reader.cpp
  capture/src/input_device.cpp
)
add_library(sensei::capture_files ALIAS sensei_capture_files)
target_include_directories(sensei_capture_files
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/capture/include ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(sensei_capture_files
  PUBLIC sensei::engine_model PRIVATE nlohmann_json::nlohmann_json)
add_library(sensei_capture
  capture/src/recording.cpp
  capture/src/recording_checks.cpp
  capture/src/recording_repair.cpp
)
add_library(sensei::capture ALIAS sensei_capture)
target_link_libraries(sensei_capture
  PUBLIC sensei::capture_files sensei::engine PRIVATE nlohmann_json::nlohmann_json)

# Method: Sensei's method between the learning and planning libraries and the commands, with no
# pictures, reports or window: the Expert interface and the oracle, the question loop of active
# learning (Algorithm 1 with Algorithm 2's tasks), the recording-usability
# rule, the learning run (Eq. 1 and the plan rounds, answers as constraints, intervals), the
# evaluation against the ground truth, the verdict's checks and the person model's settings.
add_library(sensei_method
  method/src/truth_evaluation.cpp
  method/src/planning_values.cpp
  method/src/uncertainty.cpp
  method/src/experts.cpp
  method/src/recording_use.cpp
  method/src/learning_run.cpp
  method/src/answers.cpp
  method/src/verdict.cpp
  method/src/untestable.cpp
  method/src/person_settings.cpp
  method/src/question_loop.cpp
)
add_library(sensei::method ALIAS sensei_method)
target_include_directories(sensei_method PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/method/include)
target_link_libraries(sensei_method
  PUBLIC sensei::app_common sensei::capture sensei::engine sensei::learning sensei::planning
         nlohmann_json::nlohmann_json)

# Live: the window (SDL2), the keyboard, game controllers and 3D mice (libspnav, through
# spacenavd), their input configuration, the replay viewer, and the experts that use them: the
# interactive expert and the person model (a headless person pressing the live keyboard's keys).
# The only app part that links SDL2 and libspnav; the commands (cli) link it, the experiments
# and the pipeline do not.
add_library(sensei_live
  live/src/input_config.cpp
  live/src/probe_controls.cpp
  live/src/live_view.cpp
  live/src/live_devices.cpp
  live/src/live_take.cpp
  live/src/frame_worker.cpp
  live/src/live_expert.cpp
  live/src/person_model.cpp
)
add_library(sensei::live ALIAS sensei_live)
target_include_directories(sensei_live PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/live/include)
target_link_libraries(sensei_live
  PUBLIC sensei::capture sensei::engine_render sensei::app_pictures sensei::method
  PRIVATE sensei::planning SDL2::SDL2 PkgConfig::SPNAV nlohmann_json::nlohmann_json)

# Pipeline: the runs of the commands on top of the method: the active-learning run with its
# preference graph (its expert made by a factory: the oracle here, the live window's experts in
# the cli), the main job's stages, reports and comparison pictures, the values' report and
# picture, and run folders.
add_library(sensei_pipeline
  pipeline/src/uncertainty_report.cpp
  pipeline/src/main_job_report.cpp
  pipeline/src/preference_picture.cpp
  pipeline/src/active_run.cpp
  pipeline/src/active_setup.cpp
  pipeline/src/run_record.cpp
  pipeline/src/run_settings.cpp
  pipeline/src/comparison_views.cpp
  pipeline/src/main_job_stages.cpp
  pipeline/src/main_job.cpp
)
add_library(sensei::pipeline ALIAS sensei_pipeline)
target_include_directories(sensei_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/include)
target_link_libraries(sensei_pipeline
  PUBLIC sensei::method sensei::app_pictures sensei::capture sensei::engine
         sensei::engine_render sensei::learning sensei::planning nlohmann_json::nlohmann_json
  PRIVATE TBB::tbb PkgConfig::GVC PkgConfig::PLPLOT)

# Experiments: the seed's experiments (Table 1, generalisation, active learning over trials, the
# planar environment), shards and their merge, and the tables, plots and outputs of a run.
add_library(sensei_experiment
  experiment/src/experiment_run.cpp
  experiment/src/experiment_registry.cpp
  experiment/src/experiment_record.cpp
  experiment/src/experiment_support.cpp
  experiment/src/experiment_tables.cpp
  experiment/src/experiment_plots.cpp
  experiment/src/experiment_outputs.cpp
  experiment/src/generalize_experiment.cpp
  experiment/src/active_experiment.cpp
  experiment/src/uncertainty_experiments.cpp
  experiment/src/uncertainty_plans.cpp
)
add_library(sensei::experiment ALIAS sensei_experiment)
target_include_directories(sensei_experiment PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/experiment/include)
target_link_libraries(sensei_experiment PUBLIC sensei::pipeline PRIVATE TBB::tbb PkgConfig::PLPLOT)

# The command line: one source file per command, each parsing its flags, calling the libraries
# above and printing.
add_library(sensei_cli
  cli/src/cli.cpp
  cli/src/flag_checks.cpp
  cli/src/output_checks.cpp
  cli/src/person_flags.cpp
  cli/src/live_experts.cpp
  cli/src/scene_command.cpp
  cli/src/simulate_command.cpp
  cli/src/record_command.cpp
  cli/src/replay_command.cpp
  cli/src/demos_command.cpp
  cli/src/tasks_command.cpp
  cli/src/learn_command.cpp
  cli/src/plan_command.cpp
  cli/src/benchmark_command.cpp
  cli/src/active_command.cpp
  cli/src/compare_command.cpp
  cli/src/experiment_command.cpp
  cli/src/demo_command.cpp
)
add_library(sensei::cli ALIAS sensei_cli)
target_include_directories(sensei_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli/src)
target_link_libraries(sensei_cli PUBLIC sensei::experiment sensei::pipeline sensei::live CLI11::CLI11)

add_executable(sensei cli/src/main.cpp)
target_link_libraries(sensei PRIVATE sensei::large_page_allocation)
target_link_libraries(sensei PRIVATE sensei_cli)
install(TARGETS sensei RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The organ-scene generator (assets/scenes/organs*.json and their meshes).
add_executable(sensei_organ_scene tools/organ_scene.cpp)
target_link_libraries(sensei_organ_scene PRIVATE sensei::learning sensei::app_common CLI11::CLI11)
