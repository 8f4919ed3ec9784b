# cmake -P script run by the `fuzzers` build target (tests/CMakeLists.txt): configures and builds the clang + libFuzzer
# configuration of this source tree in FUZZ_DIR (incremental on later runs). -O1 with line tables
# only: the sanitizers' reports name files and lines, and the build takes less CPU than -O2 -g.
foreach(var SOURCE_DIR FUZZ_DIR CLANGXX)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "build_fuzzers.cmake: -D${var}=... is required")
  endif()
endforeach()
execute_process(
  COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${FUZZ_DIR} -DCMAKE_CXX_COMPILER=${CLANGXX}
          -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -gline-tables-only -DNDEBUG"
          -DSENSEI_FUZZ=ON -DSENSEI_BUILD_TESTS=OFF
  RESULT_VARIABLE configured)
if(NOT configured EQUAL 0)
  message(FATAL_ERROR "configuring the fuzz build failed")
endif()
include(ProcessorCount)
ProcessorCount(jobs)
execute_process(
  COMMAND ${CMAKE_COMMAND} --build ${FUZZ_DIR} --parallel ${jobs}
          --target demo_fuzz task_fuzz script_fuzz scene_fuzz mesh_fuzz sensitivities_fuzz path_fuzz
          input_config_fuzz
  RESULT_VARIABLE built)
if(NOT built EQUAL 0)
  message(FATAL_ERROR "building the fuzz targets failed")
endif()
foreach(target demo task script scene mesh sensitivities path input_config)
  file(MAKE_DIRECTORY ${FUZZ_DIR}/corpus/${target} ${FUZZ_DIR}/artifacts)
endforeach()
