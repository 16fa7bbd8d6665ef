find_package(GTest REQUIRED)
include(GoogleTest)

# Unit and end-to-end tests of the core on synthetic data.
# Tests mirror the sources: core/<pipeline>/ beside the shared ones. Test
# helpers are included from the tests folder ("cli_run.h", "widgets/test_app.h").
include_directories("${CMAKE_CURRENT_SOURCE_DIR}")
file(GLOB_RECURSE ORCHARD_CORE_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp")
list(REMOVE_ITEM ORCHARD_CORE_TESTS "${CMAKE_CURRENT_SOURCE_DIR}/core/toy/toy_cli_main.cpp")
add_executable(orchard_core_tests ${ORCHARD_CORE_TESTS})
target_link_libraries(orchard_core_tests PRIVATE orchard_core GTest::gtest_main orchard_warnings)
target_compile_definitions(orchard_core_tests PRIVATE ORCHARD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET orchardlab-cli)
  # End-to-end tests drive the real CLI binary.
  target_compile_definitions(orchard_core_tests PRIVATE ORCHARD_CLI="$<TARGET_FILE:orchardlab-cli>")
  add_dependencies(orchard_core_tests orchardlab-cli)
  # The same command line with the tests' toy pipeline registered (core/toy):
  # a new pipeline needs no change to the CLI.
  add_executable(orchard_toy_cli core/toy/toy_cli_main.cpp core/toy/toy_pipeline.cpp)
  target_link_libraries(orchard_toy_cli PRIVATE orchard_cli orchard_warnings)
  target_compile_definitions(orchard_core_tests PRIVATE ORCHARD_TOY_CLI="$<TARGET_FILE:orchard_toy_cli>")
  add_dependencies(orchard_core_tests orchard_toy_cli)
endif()
gtest_discover_tests(orchard_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "core")

# Tests on the real recordings in ../shared/data (label: realdata). Under CI=true
# a missing data folder fails instead of skipping.
file(GLOB ORCHARD_REALDATA_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/realdata/*.cpp")
if(ORCHARD_REALDATA_TESTS)
  add_executable(orchard_realdata_tests ${ORCHARD_REALDATA_TESTS})
  target_link_libraries(orchard_realdata_tests PRIVATE orchard_core GTest::gtest_main orchard_warnings)
  target_compile_definitions(orchard_realdata_tests PRIVATE
    ORCHARD_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  if(TARGET orchardlab-cli)
    target_compile_definitions(orchard_realdata_tests PRIVATE ORCHARD_CLI="$<TARGET_FILE:orchardlab-cli>")
    add_dependencies(orchard_realdata_tests orchardlab-cli)
  endif()
  gtest_discover_tests(orchard_realdata_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "realdata")
endif()

# Widget tests (label: widgets): rendering under Xvfb, the offscreen fallback,
# and the check that no binary loads Qt5.
if(ORCHARD_BUILD_GUI)
  add_subdirectory(widgets)
endif()

# libFuzzer targets (label: fuzz), only in a clang build with ORCHARD_FUZZ=ON.
if(ORCHARD_FUZZ)
  add_subdirectory(fuzz)
endif()

if(ORCHARD_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
