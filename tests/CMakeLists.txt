find_package(GTest REQUIRED)
include(GoogleTest)

# Under the sanitizers the test code itself (gtest and Eigen glue around calls into the
# libraries, which keep their optimisation) is compiled without optimisation: instrumented
# optimised builds of the test files took minutes each on a two-core machine.
if(NSQ_SANITIZE)
  add_compile_options(-O0)
endif()

# nsq_add_unit_test(NAME SOURCE... LIBS lib...): one gtest executable, every case a ctest test
# labelled `unit`. Tests find the repository's files through NSQ_SOURCE_DIR.
function(nsq_add_unit_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} nsq_test_support GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${NSQ_WARNINGS})
  gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endfunction()

add_library(nsq_test_support INTERFACE)
target_include_directories(nsq_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(nsq_test_support INTERFACE
  NSQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  NSQ_BINARY="$<TARGET_FILE:nsq>")
target_link_libraries(nsq_test_support INTERFACE GTest::gtest Eigen3::Eigen)

# Counts every heap allocation of the executable it is linked into (tests/allocation_counter.hpp).
add_library(nsq_allocation_counter OBJECT allocation_counter.cpp)
target_compile_options(nsq_allocation_counter PRIVATE ${NSQ_WARNINGS})

# Python scripts run with Debian's interpreter (/usr/bin/python3), which has the Debian
# packages the tests use (python3-pykdl), whatever python3 comes first on PATH.
find_program(NSQ_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)

if(NSQ_BUILD_TESTS)
  foreach(dir core collision app crosscheck viewer python)
    add_subdirectory(${dir})
  endforeach()
  add_test(NAME assets.regenerate_byte_for_byte
           COMMAND ${NSQ_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/assets/generate_assets.py --check)
  set_tests_properties(assets.regenerate_byte_for_byte PROPERTIES LABELS unit)
  add_test(NAME assets.arms_regenerate_byte_for_byte
           COMMAND ${NSQ_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/assets/generate_arms.py --check)
  set_tests_properties(assets.arms_regenerate_byte_for_byte PROPERTIES LABELS unit)
  add_test(NAME data.panda_hand_regenerate_byte_for_byte
           COMMAND ${NSQ_SYSTEM_PYTHON}
                   ${PROJECT_SOURCE_DIR}/tests/data/panda_hand/generate_hand_files.py --check)
  set_tests_properties(data.panda_hand_regenerate_byte_for_byte PROPERTIES LABELS unit)
  # Issue 18: assimp is loaded only for a mesh no disk cache holds.
  add_test(NAME app.assimp_loaded_only_for_uncached_meshes
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/lazy_assimp.sh $<TARGET_FILE:nsq>
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(app.assimp_loaded_only_for_uncached_meshes PROPERTIES LABELS unit)
endif()

if(NSQ_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# Issue 18: a one-node Slurm cluster (slurm-wlm, munge; as root) runs a sweep's `--slurm` job
# script, and the merged result equals the one-process sweep byte for byte. Label `cluster`.
add_test(NAME cluster.slurm_sweep_merges_byte_for_byte
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster/slurm_cluster.sh $<TARGET_FILE:nsq>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cluster.slurm_sweep_merges_byte_for_byte PROPERTIES LABELS cluster
                     TIMEOUT 300)
