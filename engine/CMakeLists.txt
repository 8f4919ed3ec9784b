# sensei::engine_model — the scene model and Sensei's file formats: scenes and their meshes,
# tasks and collision planes, paths, sensitivities, simulation settings, JSON reading and the
# errors that name a file and field. What reads a file needs only this (the fuzz build compiles
# just it and the capture's readers).
add_library(sensei_engine_model
  src/error.cpp
  src/json_reader.cpp
  src/input_file.cpp
  src/geometry.cpp
  src/mesh.cpp
  src/mesh_checks.cpp
  src/scene.cpp
  src/scene_loader.cpp
  src/name_list.cpp
  src/path.cpp
  src/sensitivities.cpp
  src/simulation_settings.cpp
  src/collision_planes.cpp
  src/task.cpp
)
add_library(sensei::engine_model ALIAS sensei_engine_model)
target_include_directories(sensei_engine_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensei_engine_model
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE assimp::assimp)

# sensei::engine — the model above with voxels and SDF, the deformation cost, the features and
# the Bullet soft-body simulation. Knows no planner, learner or screen.
add_library(sensei_engine
  src/voxel_grid.cpp
  src/distance_transform.cpp
  src/voxelizer.cpp
  src/voxel_model.cpp
  src/probe_rasterizer.cpp
  src/deformation_cost.cpp
  src/tet_mesh.cpp
  src/feature_extractor.cpp
  src/soft_body_active.cpp
  src/soft_body_contact.cpp
  src/soft_body_face_contact.cpp
  src/soft_body_undo.cpp
  src/soft_body_model.cpp
  src/soft_body_queries.cpp
  src/soft_body_simulation.cpp
  src/soft_body_solver.cpp
)
add_library(sensei::engine ALIAS sensei_engine)
target_link_libraries(sensei_engine
  PUBLIC sensei::engine_model
  PRIVATE TBB::tbb PkgConfig::BULLET)

# The global operator new that marks blocks of 2 MiB or more for transparent huge pages
# (src/large_page_allocation.cpp): an object library, so that each program (the `sensei` binary,
# the test programs, the benchmarks) links the replacement itself. Not in the sanitizer builds,
# whose runtime replaces operator new to check every new against its delete.
if(SENSEI_SANITIZE OR SENSEI_FUZZ)
  add_library(sensei_large_page_allocation INTERFACE)
else()
  add_library(sensei_large_page_allocation OBJECT src/large_page_allocation.cpp)
endif()
add_library(sensei::large_page_allocation ALIAS sensei_large_page_allocation)

# sensei::engine_render — offscreen rendering (OSMesa), scene views, PNG and MP4 output. Its own
# target so that only what draws links OpenCV: learning and planning do not. OSMesa is loaded at
# run time (dlopen) so that a missing library is a clear error, not a binary that will not start;
# its headers are not needed. PNG goes through libpng directly, MP4 through the video module
# below, loaded on first use: OpenCV's image and video modules bring about 240 shared libraries
# (FFmpeg, GStreamer, GDAL), whose loading cost every process 0.15 s of CPU at start.
add_library(sensei_engine_render
  src/action_view.cpp
  src/png.cpp
  src/renderer.cpp
  src/scene_view.cpp
  src/video_recorder.cpp
)
add_library(sensei::engine_render ALIAS sensei_engine_render)
# Compiled on its own: the renderer's Impl holds a type of its file's anonymous namespace, which
# GCC flags (-Wsubobject-linkage) once the file is included into a unity batch.
set_source_files_properties(src/renderer.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_link_libraries(sensei_engine_render
  PUBLIC sensei::engine opencv_core opencv_imgproc
  PRIVATE PNG::PNG ${CMAKE_DL_LIBS})

# libsensei_video.so: OpenCV's VideoWriter and VideoCapture behind the small interface of
# src/video_module.hpp, which the engine loads with dlopen when a video is first written or read.
# Found beside an installed binary (<prefix>/<libdir>/sensei/), else where this build wrote it.
add_library(sensei_video MODULE src/video_module.cpp)
target_link_libraries(sensei_video PRIVATE opencv_core opencv_videoio)
set_target_properties(sensei_video PROPERTIES CXX_VISIBILITY_PRESET hidden)
add_dependencies(sensei_engine_render sensei_video)
set(SENSEI_VIDEO_MODULE_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/sensei")
target_compile_definitions(sensei_engine_render PRIVATE
  SENSEI_BUILD_VIDEO_MODULE="$<TARGET_FILE:sensei_video>"
  SENSEI_INSTALL_VIDEO_MODULE_RELATIVE="${SENSEI_VIDEO_MODULE_INSTALL_DIR}/$<TARGET_FILE_NAME:sensei_video>")
install(TARGETS sensei_video LIBRARY DESTINATION "${SENSEI_VIDEO_MODULE_INSTALL_DIR}")
