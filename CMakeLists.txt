cmake_minimum_required(VERSION 3.25)
# C is enabled only because VTK's config needs MPI::MPI_C (pulled in through PCL).
project(OrchardLab VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # The pipelines are only usable optimised; debug builds are opt-in.
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ORCHARD_BUILD_TESTS "Build the test suite" ON)
option(ORCHARD_BUILD_BENCHMARKS "Build the benchmarks in tests/bench" ON)
# The Qt6/VTK workbench; OFF gives a headless build (core, CLI, core tests).
option(ORCHARD_BUILD_GUI "Build the Qt6 widgets and the GUI" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(OrchardCompiler)
include(OrchardSanitizers)
include(OrchardDependencies)
include(OrchardVersion)

add_subdirectory(core)
# Coverage for the fuzzer inside the readers (cmake/OrchardSanitizers.cmake).
orchard_fuzz_instrument(orchard_core)
if(ORCHARD_BUILD_GUI)
  add_subdirectory(widgets)
endif()
add_subdirectory(app)
if(ORCHARD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
