cmake_minimum_required(VERSION 3.22)
project(nsq VERSION 0.1.0 DESCRIPTION "Null-space-quality obstacle avoidance simulator" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(NSQ_BUILD_TESTS "Build the unit and scenario tests" ON)
option(NSQ_BUILD_BENCHMARKS "Build the Google Benchmark suite in tests/bench" OFF)
option(NSQ_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

option(NSQ_BUILD_PYTHON "Build the Python module nsq (pybind11) and its tests" ON)
# Debian's own interpreter, which has Debian's python3-* packages; the python3 first on PATH
# may be another one.
set(NSQ_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")

option(NSQ_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)

if(NSQ_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "NSQ_FUZZ needs clang++ (libFuzzer): configure with CXX=clang++")
  endif()
  add_compile_options(-fsanitize=address,fuzzer-no-link -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address)
endif()

if(NSQ_SANITIZE)
  # Every target, tests included: a finding aborts the process with a report (make test-sanitize).
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(console_bridge REQUIRED)
find_package(fcl REQUIRED)
find_package(assimp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)

# Debian's BulletConfig-float64.cmake carries relative paths and lists libraries that are not
# installed, so the double-precision libraries are found by hand.
find_path(NSQ_BULLET_INCLUDE_DIR btBulletDynamicsCommon.h PATH_SUFFIXES bullet REQUIRED)
add_library(nsq_bullet INTERFACE)
foreach(component BulletDynamics BulletCollision LinearMath)
  find_library(NSQ_${component}_LIBRARY ${component}-float64 REQUIRED)
  target_link_libraries(nsq_bullet INTERFACE ${NSQ_${component}_LIBRARY})
endforeach()
target_include_directories(nsq_bullet SYSTEM INTERFACE ${NSQ_BULLET_INCLUDE_DIR})
target_compile_definitions(nsq_bullet INTERFACE BT_USE_DOUBLE_PRECISION)

set(NSQ_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)

add_subdirectory(core)
add_subdirectory(collision)
add_subdirectory(app)

if(NSQ_BUILD_TESTS OR NSQ_BUILD_BENCHMARKS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(NSQ_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
