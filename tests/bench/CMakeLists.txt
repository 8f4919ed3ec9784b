# Google Benchmark programs; `./run.sh bench` runs them pinned to one core and writes JSON.
add_executable(cost_bench cost_bench.cpp)
target_link_libraries(cost_bench PRIVATE sensei::engine benchmark::benchmark)
target_compile_definitions(cost_bench PRIVATE SENSEI_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")

add_executable(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE sensei::engine benchmark::benchmark)
target_compile_definitions(sim_bench PRIVATE SENSEI_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")

add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE sensei::engine benchmark::benchmark)
target_compile_definitions(render_bench PRIVATE SENSEI_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")

add_executable(replay_bench replay_bench.cpp)
target_link_libraries(replay_bench PRIVATE sensei_app_lib benchmark::benchmark)
target_compile_definitions(replay_bench PRIVATE SENSEI_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
add_executable(active_bench active_bench.cpp)
target_link_libraries(active_bench PRIVATE sensei::learning benchmark::benchmark)
target_compile_definitions(active_bench PRIVATE SENSEI_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
add_executable(plan_bench plan_bench.cpp)
target_link_libraries(plan_bench PRIVATE sensei::planning benchmark::benchmark)
target_compile_definitions(plan_bench PRIVATE SENSEI_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
