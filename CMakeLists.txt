cmake_minimum_required(VERSION 3.22)
project(ssf VERSION 0.1.0 LANGUAGES CXX)

# Release unless the user asks otherwise; flags stay portable (no -march=native).
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SSF_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SSF_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(SSF_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(SSF_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(SSF_WITH_TORCH "Build the libtorch parts (learned/)" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(SsfCompileOptions)
include(SsfDependencies)
include(GNUInstallDirs)

# Real data beside the checkout (see ../shared/data/README.md); tests skip when absent.
set(SSF_SHARED_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder with the real EuRoC/KITTI excerpts used by tests")

add_subdirectory(core)
add_subdirectory(estimator)
add_subdirectory(datasets)
add_subdirectory(simulator)
add_subdirectory(degradations)
add_subdirectory(evaluation)
add_subdirectory(report)
add_subdirectory(frontends)
add_subdirectory(learned)
add_subdirectory(pipeline)
add_subdirectory(experiment)
add_subdirectory(tools)

if(SSF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SSF_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(SSF_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

include(SsfPackage)
