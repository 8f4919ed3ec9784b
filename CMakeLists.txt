cmake_minimum_required(VERSION 3.22)
project(sensei VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "SENSitivity Estimation from Expert Insertions")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SENSEI_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SENSEI_BUILD_TESTS "Build the test suite and benchmarks" ON)
# `./run.sh test` turns this off: no test runs those programs (solver_bench, which one does, is
# built with the tests either way); `./run.sh bench` and `./run.sh build` turn it on.
option(SENSEI_BUILD_BENCHMARKS "With the tests, build the benchmark programs of tests/bench" ON)
option(SENSEI_FUZZ "Build the libFuzzer targets (clang only; everything instrumented)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
# GNU gold links the test programs and benchmarks about five times faster than the default
# linker (the `sensei` binary: 0.2 s of CPU against 1.2 s).
include(CheckLinkerFlag)
check_linker_flag(CXX -fuse-ld=gold SENSEI_HAS_GOLD)
if(SENSEI_HAS_GOLD AND NOT SENSEI_SANITIZE AND NOT SENSEI_FUZZ)
  add_link_options(-fuse-ld=gold)
endif()
if(SENSEI_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SENSEI_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
# Where the installed binary finds its assets, relative to the install prefix.
set(SENSEI_INSTALL_ASSETS_DIR "${CMAKE_INSTALL_DATADIR}/sensei/assets")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(assimp REQUIRED)
find_package(TBB REQUIRED)
find_package(PNG REQUIRED)  # PNG::PNG: the pictures (engine/src/png.cpp)
find_package(CLI11 REQUIRED)
# Bullet: its CMake config lists a library Debian does not ship and gives relative paths, so use
# pkg-config, double precision (the define and the libraries must match).
find_package(PkgConfig REQUIRED)
# OpenCV: Debian ships OpenCVConfig.cmake only in libopencv-dev, which pulls every module (VTK
# among them); the per-module -dev packages Sensei installs have the headers and libraries, so
# without the config make the same imported targets (opencv_core, ...) from those files.
find_package(OpenCV 4 QUIET COMPONENTS core imgproc imgcodecs videoio)
if(NOT OpenCV_FOUND)
  find_path(SENSEI_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
  foreach(_module core imgproc imgcodecs videoio)
    find_library(SENSEI_OPENCV_${_module}_LIBRARY opencv_${_module} REQUIRED)
    add_library(opencv_${_module} UNKNOWN IMPORTED)
    set_target_properties(opencv_${_module} PROPERTIES
      IMPORTED_LOCATION "${SENSEI_OPENCV_${_module}_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${SENSEI_OPENCV_INCLUDE_DIR}")
  endforeach()
  message(STATUS "OpenCV: per-module packages in ${SENSEI_OPENCV_INCLUDE_DIR} (no OpenCVConfig.cmake)")
endif()
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
# Planning: OMPL ships variables, not targets (sensei_ompl wraps them). Learning: NLopt.
find_package(ompl 1.5 REQUIRED)
add_library(sensei_ompl INTERFACE)
target_include_directories(sensei_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
# Debian's omplConfig also lists unversioned Boost .so files that only Boost's -dev packages ship;
# libompl.so records its own dependencies, so link the listed files that exist.
set(SENSEI_OMPL_LIBRARIES "")
foreach(_lib ${OMPL_LIBRARIES})
  if(IS_ABSOLUTE "${_lib}" AND EXISTS "${_lib}")
    list(APPEND SENSEI_OMPL_LIBRARIES "${_lib}")
  endif()
endforeach()
target_link_libraries(sensei_ompl INTERFACE ${SENSEI_OMPL_LIBRARIES})
find_package(NLopt 2.7 REQUIRED CONFIG)  # target NLopt::nlopt; nlopt.hpp is a header over it
# Live window, gamepad (SDL2) and 3D mouse (libspnav, talks to spacenavd).
find_package(SDL2 REQUIRED)
pkg_check_modules(SPNAV REQUIRED IMPORTED_TARGET spnav)
# Graphviz (libgvc): the preference graph's layout.
pkg_check_modules(GVC REQUIRED IMPORTED_TARGET libgvc)
# PLplot: the experiments' plots (PNG through its cairo driver, SVG).
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot-c++)
# cmark-gfm: report.md as report.html.
pkg_check_modules(CMARK REQUIRED IMPORTED_TARGET libcmark-gfm)

# Unity builds (CMake's UNITY_BUILD): each library and program compiles as a few large
# translation units, so shared headers and templates are compiled once per batch, not per file:
# the `sensei` target from scratch took 240 s of CPU against 650 s file by file on this project's
# 2-core machine; the test programs 364 s against 627 s. A file's own helpers (in its anonymous
# namespace) therefore need names no other file of the same program uses.
# -DCMAKE_UNITY_BUILD=OFF builds everything file by file.
if(NOT DEFINED CMAKE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
endif()
# Up to 16 files a batch (CMake's default is 8): the engine's 30 files as 2 batches instead of 4,
# 37 s of CPU against 48 s; most other targets become one batch.
if(NOT DEFINED CMAKE_UNITY_BUILD_BATCH_SIZE)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 16)
endif()

# Modules, in dependency order: engine <- planning, learning <- app.
add_subdirectory(engine)
add_subdirectory(learning)
add_subdirectory(planning)
add_subdirectory(app)

install(DIRECTORY assets/ DESTINATION "${SENSEI_INSTALL_ASSETS_DIR}")

if(SENSEI_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(SENSEI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
