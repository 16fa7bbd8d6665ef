# orchard_core: every algorithm, file format and evaluation. PCL, OpenCV and
# Eigen only -- never Qt or VTK (checked below and by the before-stop hook).
file(GLOB_RECURSE ORCHARD_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
set(_presets_cpp "${CMAKE_CURRENT_BINARY_DIR}/builtin_presets.cpp")
file(GLOB _preset_files CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/resources/presets/*.json")
add_custom_command(OUTPUT "${_presets_cpp}"
  COMMAND ${CMAKE_COMMAND} -DPRESET_DIR=${PROJECT_SOURCE_DIR}/resources/presets -DOUTPUT=${_presets_cpp}
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedPresets.cmake
  DEPENDS ${_preset_files} ${PROJECT_SOURCE_DIR}/cmake/EmbedPresets.cmake
  COMMENT "Embedding presets")
add_library(orchard_core STATIC ${ORCHARD_CORE_SOURCES} "${_presets_cpp}")
target_include_directories(orchard_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(orchard_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json ${OpenCV_LIBS}
  PRIVATE pcl_common pcl_io pcl_sample_consensus pcl_segmentation pcl_filters pcl_search pcl_kdtree
          orchard_warnings qhull_r)
target_include_directories(orchard_core SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(orchard_core PRIVATE ${PCL_DEFINITIONS})
# Only provenance.cpp sees the commit, so a new commit recompiles one file.
set_source_files_properties(framework/provenance.cpp PROPERTIES COMPILE_DEFINITIONS
  "ORCHARD_VERSION=\"${PROJECT_VERSION}\";ORCHARD_GIT_COMMIT=\"${ORCHARD_GIT_COMMIT}\"")
target_link_libraries(orchard_core PRIVATE SQLite::SQLite3)
if(ORCHARD_HAVE_ROS1)
  target_link_libraries(orchard_core PRIVATE ${ORCHARD_ROS1_LIBS})
  set_property(SOURCE io/bag/ros1_bag.cpp APPEND PROPERTY INCLUDE_DIRECTORIES ${ORCHARD_ROS1_INCLUDES})
  set_property(SOURCE io/bag/ros1_bag.cpp APPEND PROPERTY COMPILE_DEFINITIONS ORCHARD_HAVE_ROS1)
endif()
set_target_properties(orchard_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# sqrt without errno lets the compiler vectorise the per-point loops.
target_compile_options(orchard_core PRIVATE -fno-math-errno -fopenmp-simd)
# The trunk pipeline's per-point passes select with conditionals (a point
# ahead of the sensor, within the range); GCC if-converts -- and so
# vectorises -- a conditional division or comparison only when floating-point
# operations may not trap. No value changes: exceptions flags are never read.
set_source_files_properties(trunks/ground_extract.cpp trunks/sampling.cpp
                            trunks/sampling_density.cpp trunks/ground_plane.cpp
                            PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
orchard_forbid_gui_links(orchard_core)
