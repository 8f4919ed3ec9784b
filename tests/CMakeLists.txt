# Tests mirror the source folders (tests/app/cli runs the `sensei` binary, one file per command);
# benchmarks live in bench/.
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
include(GoogleTest)

set(SENSEI_TEST_DATA_DEFS
  SENSEI_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
  SENSEI_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  SENSEI_BINARY="$<TARGET_FILE:sensei>"
  SENSEI_BUILD_DIR="${PROJECT_BINARY_DIR}"
  SENSEI_CMAKE_COMMAND="${CMAKE_COMMAND}")

# The small scenes and temporary files every test program shares, compiled once.
add_library(sensei_test_scenes STATIC engine/test_scenes.cpp)
target_link_libraries(sensei_test_scenes PUBLIC sensei::engine nlohmann_json::nlohmann_json)
target_include_directories(sensei_test_scenes PUBLIC engine)
target_compile_definitions(sensei_test_scenes PRIVATE ${SENSEI_TEST_DATA_DEFS})

# LABEL: unit (libraries called in-process; `ctest -L unit` is the quick answer), integration
# (runs the `sensei` binary or a window, seconds each), slow (whole pipelines and experiments,
# minutes). The fuzzers below are labelled fuzz.
function(sensei_test name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBS;PROPERTIES" ${ARGN})
  if(NOT ARG_LABEL)
    message(FATAL_ERROR "sensei_test(${name}): LABEL unit, integration or slow is required")
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} sensei_test_scenes GTest::gtest
    GTest::gtest_main sensei::large_page_allocation)
  target_compile_definitions(${name} PRIVATE ${SENSEI_TEST_DATA_DEFS}
    $<$<BOOL:${SENSEI_SANITIZE}>:SENSEI_SANITIZED>)
  # LSAN_OPTIONS matters only in `./run.sh test asan`: it names system libraries' process-lifetime
  # allocations (tests/lsan.supp), nothing of Sensei's.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS ${ARG_LABEL}
               ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp"
               ${ARG_PROPERTIES})
endfunction()

sensei_test(engine_tests LABEL unit
  SOURCES
    engine/scene_loader_test.cpp
    engine/mesh_test.cpp
    engine/voxelizer_test.cpp
    engine/distance_transform_test.cpp
    engine/voxel_model_test.cpp
    engine/probe_rasterizer_test.cpp
    engine/deformation_cost_test.cpp
    engine/path_test.cpp
    engine/sensitivities_test.cpp
    engine/simulation_settings_test.cpp
    engine/tet_mesh_test.cpp
    engine/feature_extractor_test.cpp
    engine/soft_body_simulation_test.cpp
    engine/soft_body_contact_test.cpp
    engine/collision_planes_test.cpp
    engine/task_test.cpp
    engine/json_reader_test.cpp
    engine/seeding_test.cpp
    engine/name_list_test.cpp
  LIBS sensei::engine assimp::assimp)
# Offscreen rendering, scene views and video: the only engine part that links OpenCV.
sensei_test(engine_render_tests LABEL unit SOURCES engine/renderer_test.cpp
  engine/action_view_test.cpp
  LIBS sensei::engine_render opencv_imgcodecs)

sensei_test(learning_tests LABEL unit
  SOURCES
    learning/smooth_noise_test.cpp
    learning/bootstrap_intervals_test.cpp
    learning/path_sampler_test.cpp
    learning/demonstration_samples_test.cpp
    learning/recovery_test.cpp
    learning/recovery_answers_test.cpp
    learning/rank_prior_test.cpp
    learning/bootstrap_test.cpp
  LIBS sensei::learning TBB::tbb)
# Active learning: Algorithm 1 and Algorithm 2.
sensei_test(learning_active_tests LABEL unit
  SOURCES
    learning/preference_graph_test.cpp
    learning/information_selector_test.cpp
    learning/task_generation_test.cpp
    learning/organ_task_generation_test.cpp
  LIBS sensei::learning)
sensei_test(planning_tests LABEL unit SOURCES planning/topology_test.cpp planning/incremental_topology_test.cpp
  planning/planner_test.cpp planning/planner_registry_test.cpp planning/path_refinement_test.cpp
  planning/planner_benchmark_test.cpp
  LIBS sensei::planning)
sensei_test(app_capture_tests LABEL unit SOURCES app/capture/input_device_test.cpp
  app/capture/recording_test.cpp LIBS sensei::capture)
# The method library on hand-built inputs: the oracle's settings and noise, the values'
# uncertainty block, the evaluation against the truth, answers, the recording-usability rule,
# the question loop.
# Links no window, picture or report library.
sensei_test(method_tests LABEL unit
  SOURCES app/method/experts_test.cpp app/method/uncertainty_test.cpp
    app/method/truth_evaluation_test.cpp app/method/answers_test.cpp
    app/method/recording_use_test.cpp app/method/question_loop_test.cpp
  LIBS sensei::method)
# The app's domain logic in-process: experiment tables, seeds and shards, option errors and
# their flags (milliseconds).
sensei_test(app_unit_tests LABEL unit
  SOURCES app/experiment/experiment_tables_test.cpp app/experiment/experiment_record_test.cpp
    app/pipeline/main_job_stages_test.cpp app/pipeline/verdict_test.cpp
    app/pipeline/uncertainty_report_test.cpp
    app/pipeline/run_record_test.cpp app/pipeline/expert_factory_test.cpp
  LIBS sensei::experiment)
# The pipeline and the experiments do not link the live window: the program of their unit tests
# has no SDL2 or libspnav among its libraries.
add_test(NAME Layering.ThePipelineAndTheExperimentsLinkNoWindowLibrary
  COMMAND sh -c "! ldd '$<TARGET_FILE:app_unit_tests>' | grep -E 'libSDL2|libspnav'")
set_tests_properties(Layering.ThePipelineAndTheExperimentsLinkNoWindowLibrary PROPERTIES LABELS unit)
# The commands' own logic: flag checks, and the experts of `sensei active` and `sensei demo`.
sensei_test(cli_unit_tests LABEL unit
  SOURCES app/cli/flag_checks_test.cpp app/cli/live_experts_test.cpp
  LIBS sensei::cli)
# The person-model expert: takes by keys in the simulation, replays, seeds (seconds).
sensei_test(app_person_tests LABEL unit SOURCES app/live/person_model_test.cpp
  LIBS sensei::live)
sensei_test(app_tests LABEL integration SOURCES app/cli/cli_test.cpp app/cli/learn_command_test.cpp
  app/cli/plan_command_test.cpp app/cli/run_folder_test.cpp
  LIBS sensei::pipeline nlohmann_json::nlohmann_json)
add_dependencies(app_tests sensei)
# Full disks (RLIMIT_FSIZE), links at outputs, deep JSON, FIFOs and devices, huge speeds.
sensei_test(app_reliability_tests LABEL integration SOURCES app/cli/reliability_test.cpp
  app/cli/output_checks_test.cpp app/cli/experiment_user_scene_test.cpp
  LIBS nlohmann_json::nlohmann_json)
add_dependencies(app_reliability_tests sensei)
# report.html: the conversion, and the page in headless Chromium (seconds).
sensei_test(app_report_tests LABEL integration SOURCES app/common/html_report_test.cpp
  LIBS sensei::app_pictures nlohmann_json::nlohmann_json)
sensei_test(app_demos_tests LABEL integration SOURCES app/cli/demos_command_test.cpp
  app/cli/demos_header_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(app_demos_tests sensei)
# Active learning with the experts; ActiveCommandLong.* runs `sensei active` on cube6 (minutes).
sensei_test(app_active_tests LABEL slow SOURCES app/cli/active_command_test.cpp LIBS sensei::pipeline nlohmann_json::nlohmann_json)
add_dependencies(app_active_tests sensei)
# `sensei experiment` and `sensei compare`: runs the binary on short budgets.
sensei_test(app_experiment_tests LABEL slow SOURCES app/cli/experiment_command_test.cpp
  app/cli/experiment_other_test.cpp LIBS nlohmann_json::nlohmann_json)
# `experiment active`: three fixture tests make the run in the build tree (whole, shard 0/2 and
# shard 1/2, side by side), a fourth merges the shards once all three are done, and each check
# of the runs is a test of its own (FIXTURES_REQUIRED waits for the merge, which waits for all).
set(active_fixture_dir ${CMAKE_CURRENT_BINARY_DIR}/fixtures/active-experiment)
sensei_test(app_experiment_active_setup LABEL slow
  SOURCES app/cli/experiment_active_setup_test.cpp
  PROPERTIES FIXTURES_SETUP active_experiment_runs)
sensei_test(app_experiment_active_merge LABEL integration
  SOURCES app/cli/experiment_active_merge_test.cpp
  PROPERTIES FIXTURES_REQUIRED active_experiment_runs FIXTURES_SETUP active_experiment)
sensei_test(app_experiment_active_tests LABEL slow SOURCES app/cli/experiment_active_test.cpp
  LIBS nlohmann_json::nlohmann_json PROPERTIES FIXTURES_REQUIRED active_experiment)
foreach(t app_experiment_active_setup app_experiment_active_merge app_experiment_active_tests)
  target_compile_definitions(${t} PRIVATE SENSEI_ACTIVE_FIXTURE="${active_fixture_dir}")
  add_dependencies(${t} sensei)
endforeach()
add_dependencies(app_experiment_tests sensei)
# `sensei demo`: one run of the whole pipeline on small budgets.
sensei_test(app_pipeline_tests LABEL slow SOURCES app/cli/demo_command_test.cpp
  LIBS sensei::engine nlohmann_json::nlohmann_json)
add_dependencies(app_pipeline_tests sensei)
# `sensei demo` on a scene where one adjacent pair gets no task: recorded untestable, the run
# and its report complete (tens of seconds).
sensei_test(app_untestable_tests LABEL integration SOURCES app/cli/demo_untestable_test.cpp
  LIBS nlohmann_json::nlohmann_json)
add_dependencies(app_untestable_tests sensei)
# Forks recorders and SIGKILLs them: its own process, so no thread pool exists at fork time.
sensei_test(app_kill_tests LABEL integration SOURCES app/capture/kill_test.cpp LIBS sensei::capture)

# Under the sanitizers only: a leak in Sensei's own code still fails a test whatever
# tests/lsan.supp suppresses (the canary leaks a buffer and must fail), and the canary without
# the leak passes, so the failure is the leak's.
if(SENSEI_SANITIZE)
  find_package(Threads REQUIRED)
  add_executable(leak_canary sanitizer/leak_canary.cpp)
  target_link_libraries(leak_canary PRIVATE Threads::Threads)
  set(canary_env "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
  add_test(NAME sanitizer_leak_in_sensei_fails COMMAND leak_canary leak)
  set_tests_properties(sanitizer_leak_in_sensei_fails PROPERTIES WILL_FAIL TRUE LABELS unit
    ENVIRONMENT "${canary_env}")
  add_test(NAME sanitizer_no_leak_passes COMMAND leak_canary free)
  set_tests_properties(sanitizer_no_leak_passes PROPERTIES LABELS unit ENVIRONMENT "${canary_env}")
endif()

# libFuzzer targets, one per reader (recording, task, input script, scene, mesh, sensitivities,
# path, input configuration): when clang is installed, the `fuzzers` target (part of the default
# build, so `cmake --build` makes it beside everything else) builds the instrumented
# configuration in <build>/fuzz, incrementally; then each fuzz_* test runs one target for a
# fixed number of inputs from a fixed seed, starting from the corpus in tests/fuzz/corpus/ (a few
# seconds each; the mesh reader loads through assimp at about 20 inputs a second, so it gets
# fewer). A longer campaign: run a target by hand with -max_total_time=SECONDS.
find_program(SENSEI_CLANGXX NAMES clang++-14 clang++)
if(SENSEI_CLANGXX)
  set(fuzz_dir ${PROJECT_BINARY_DIR}/fuzz)
  # The nested build runs its own jobs: the outer make's job-server flags are not passed on.
  add_custom_target(fuzzers ALL
    COMMAND ${CMAKE_COMMAND} -E env --unset=MAKEFLAGS --unset=MFLAGS --unset=MAKELEVEL
            ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DFUZZ_DIR=${fuzz_dir}
            -DCLANGXX=${SENSEI_CLANGXX} -P ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/build_fuzzers.cmake
    COMMENT "Building the libFuzzer targets in ${fuzz_dir}"
    VERBATIM)
  foreach(entry demo=3000 task=3000 script=3000 scene=3000 mesh=150 sensitivities=3000 path=3000
                input_config=3000)
    string(REPLACE "=" ";" parts ${entry})
    list(GET parts 0 target)
    list(GET parts 1 runs)
    add_test(NAME fuzz_${target}
      COMMAND ${fuzz_dir}/tests/fuzz/${target}_fuzz -seed=1 -runs=${runs} -timeout=10
              -rss_limit_mb=2048 -artifact_prefix=${fuzz_dir}/artifacts/${target}-
              ${fuzz_dir}/corpus/${target} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${target})
    set_tests_properties(fuzz_${target} PROPERTIES TIMEOUT 120 LABELS fuzz ENVIRONMENT
      "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
  endforeach()
else()
  message(STATUS "clang++ not found: the libFuzzer tests are not run")
endif()
sensei_test(app_task_tests LABEL integration SOURCES app/cli/tasks_command_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(app_task_tests sensei)

add_subdirectory(bench)
# docs/results.md's "Solvers side by side" table from its command, solver_bench, on the face push
# and the sideways sweep (about a minute of CPU, nearly all Bullet's), its rows read from the doc.
sensei_test(solver_table_tests LABEL slow SOURCES bench/solver_table_test.cpp
  LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(solver_table_tests PRIVATE
  SOLVER_BENCH_BINARY="$<TARGET_FILE:solver_bench>"
  SENSEI_RESULTS_MD="${PROJECT_SOURCE_DIR}/docs/results.md"
  $<$<BOOL:${SENSEI_SANITIZE}>:SENSEI_SANITIZED>)
add_dependencies(solver_table_tests solver_bench)

# The live window under Xvfb, driven by xdotool (skipped when either is missing).
find_package(X11 REQUIRED)
add_executable(x11_grab app/live/x11_grab.cpp)
target_link_libraries(x11_grab PRIVATE X11::X11 opencv_core opencv_imgcodecs)
sensei_test(live_tests LABEL integration SOURCES app/live/live_test.cpp app/live/live_take_test.cpp
  app/live/input_config_test.cpp app/live/probe_controls_test.cpp
  LIBS sensei::live nlohmann_json::nlohmann_json SDL2::SDL2)
target_compile_definitions(live_tests PRIVATE X11_GRAB_BINARY="$<TARGET_FILE:x11_grab>")
add_dependencies(live_tests sensei x11_grab)
