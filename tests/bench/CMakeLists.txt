# Google Benchmark programs; `./run.sh bench` runs them pinned to one core and writes JSON.
# Only solver_bench when SENSEI_BUILD_BENCHMARKS is off (a test runs it; `./run.sh test`).
if(SENSEI_BUILD_BENCHMARKS)
# name -> the library it measures
foreach(entry cost=sensei::engine sim=sensei::engine render=sensei::engine_render replay=sensei::capture
              active=sensei::learning learn=sensei::learning plan=sensei::planning
              live=sensei::live)
  string(REPLACE "=" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 library)
  add_executable(${name}_bench ${name}_bench.cpp)
  target_link_libraries(${name}_bench PRIVATE ${library} benchmark::benchmark
    sensei::large_page_allocation)
  target_compile_definitions(${name}_bench PRIVATE SENSEI_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
endforeach()
# The live loop pushes key events into SDL's queue itself.
target_link_libraries(live_bench PRIVATE SDL2::SDL2)
# The simulation's trust figures (refusals, pass-throughs, divergences, node speeds, refinement)
# on scenes of the test suite's builders too.
add_executable(physics_bench physics_bench.cpp)
target_link_libraries(physics_bench PRIVATE sensei::learning sensei_test_scenes benchmark::benchmark
  sensei::large_page_allocation)
target_compile_definitions(physics_bench PRIVATE SENSEI_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
# Not a benchmark: a push traced step by step, where its fast nodes come from.
add_executable(physics_trace physics_trace.cpp)
target_link_libraries(physics_trace PRIVATE sensei::engine sensei::large_page_allocation)
endif()
# Sensei's simulation beside Bullet's deformable world (btDeformableMultiBodyDynamicsWorld, in
# BulletSoftBody), which the program drives itself (bullet_deformable_world.cpp), so it links Bullet
# as the engine does.
add_executable(solver_bench solver_bench.cpp bullet_deformable_world.cpp)
target_link_libraries(solver_bench PRIVATE sensei::learning benchmark::benchmark PkgConfig::BULLET
  sensei::large_page_allocation)
target_compile_definitions(solver_bench PRIVATE SENSEI_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
