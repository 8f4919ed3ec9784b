# sensei::planning — OMPL spaces, objectives, goal regions, puncture/cut checks.
add_library(sensei_planning
  src/topology.cpp
  src/incremental_topology.cpp
  src/puncture_checker.cpp
  src/planning_model.cpp
  src/lazy_rrtstar.cpp
  src/path_refinement.cpp
  src/planner.cpp
  src/planner_benchmark.cpp
)
add_library(sensei::planning ALIAS sensei_planning)
target_include_directories(sensei_planning PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensei_planning PUBLIC sensei::engine PRIVATE sensei_ompl)
