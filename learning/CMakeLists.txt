# sensei::learning — trajectory sampling, demonstration optimizer, PIIRL, active learning.
add_library(sensei_learning
  src/smooth_noise.cpp
  src/preference_graph.cpp
  src/information_selector.cpp
  src/selector_comparison.cpp
  src/task_generation.cpp
  src/inside_map.cpp
  src/organ_scene.cpp
  src/free_channel.cpp
  src/lean_payoff.cpp
  src/path_sampler.cpp
  src/demonstration_samples.cpp
  src/recovery.cpp
  src/recovery_answers.cpp
  src/answer_constraints.cpp
  src/bootstrap.cpp
  src/bootstrap_coverage.cpp
)
add_library(sensei::learning ALIAS sensei_learning)
target_include_directories(sensei_learning PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensei_learning PUBLIC sensei::engine Eigen3::Eigen
  PRIVATE NLopt::nlopt TBB::tbb)
