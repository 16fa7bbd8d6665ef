# Benchmarks (Google Benchmark). They are not tests: run them by hand, e.g.
#   build/tests/bench/orchard_bench_trunks --benchmark_repetitions=5
find_package(benchmark REQUIRED)
# main() with the memory policy, and the ratios printed after the table.
add_library(orchard_bench_main STATIC bench_main.cpp bench_ratio.cpp)
target_link_libraries(orchard_bench_main PUBLIC orchard_core benchmark::benchmark PRIVATE orchard_warnings)
add_executable(orchard_bench_trunks bench_trunks.cpp bench_scene.cpp)
target_link_libraries(orchard_bench_trunks PRIVATE orchard_core orchard_bench_main
  pcl_common pcl_sample_consensus pcl_segmentation pcl_filters orchard_warnings)
target_include_directories(orchard_bench_trunks SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})

if(TARGET orchard_widgets)
  add_executable(orchard_bench_gui bench_gui_rerun.cpp bench_gui_repaint.cpp bench_scene.cpp)
  target_link_libraries(orchard_bench_gui PRIVATE orchard_widgets orchard_bench_main orchard_warnings)
endif()

# Apple pipeline vs plain-PCL Euclidean clustering (the GRAP frame is skipped
# when ../shared/data is missing).
add_executable(orchard_bench_apples bench_apples.cpp)
target_link_libraries(orchard_bench_apples PRIVATE orchard_core orchard_bench_main
  pcl_common pcl_search pcl_kdtree pcl_segmentation orchard_warnings)
target_include_directories(orchard_bench_apples PRIVATE "${PROJECT_SOURCE_DIR}/tests")
target_include_directories(orchard_bench_apples SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(orchard_bench_apples PRIVATE ORCHARD_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")

# The stereo pipeline (ISCC 2019): segmentation of one 384x288 image, the
# matchers on an ISCC pair's segment and on a full Middlebury pair, against
# OpenCV's StereoSGBM written as a user would (library defaults, the spec's
# P1/P2), in the same run. Real data skipped when ../shared/data is missing.
add_executable(orchard_bench_stereo bench_stereo.cpp)
target_link_libraries(orchard_bench_stereo PRIVATE orchard_core benchmark::benchmark orchard_warnings)
target_compile_definitions(orchard_bench_stereo PRIVATE ORCHARD_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")

# The convex-surface pipeline (CCVW 2014) on 320x240 and 640x480 depth
# images beside PCL's LCCP on the same images, in the same run.
add_executable(orchard_bench_convex bench_convex.cpp)
target_link_libraries(orchard_bench_convex PRIVATE orchard_core orchard_bench_main orchard_warnings)

# Readers beside the user's own way (ifstream, cv::FileStorage) and the
# synthetic apple frame's render time.
add_executable(orchard_bench_io bench_io.cpp)
target_link_libraries(orchard_bench_io PRIVATE orchard_core orchard_bench_main orchard_warnings)

# The stereo-trunks chain on a rendered 1280x720 pair: per matcher, its
# stages, and a T_O change through the chain's cache.
add_executable(orchard_bench_stereo_trunks bench_stereo_trunks.cpp)
target_link_libraries(orchard_bench_stereo_trunks PRIVATE orchard_core orchard_bench_main orchard_warnings)
