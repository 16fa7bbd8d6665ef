# libFuzzer targets for every reader of user files (ORCHARD_FUZZ=ON, clang).
# One binary per format, so corpora stay separate: fuzz_<target> with its seed
# corpus in corpus/<target>/ and minimized crashes in regressions/<target>/.
# Each binary sets its own default -max_len (ORCHARD_FUZZ_MAX_LEN in its
# source). ctest runs, per target (label "fuzz"):
#   fuzz_<target>_regressions  every file of regressions/<target>/ once
#   fuzz_<target>_smoke        $ORCHARD_FUZZ_SECONDS (default 30) s of fuzzing
#                              on a scratch copy of the corpus; fails on any crash
set(ORCHARD_FUZZ_TARGETS
  cloud_pcd cloud_ply cloud_text cloud_las
  rgbd_frame intrinsics_json intrinsics_yaml intrinsics_xml
  stereo_calib_yaml stereo_calib_txt
  frame_truth dataset session preset convex_objects bag_messages)

# Every target runs in the CI smoke. (Until OrchardLab parsed calibration YAML
# itself -- framework/calibration_yaml.cpp -- the two YAML targets could not:
# OpenCV 4.6's parser looped forever on a new malformed file nearly every 30 s.
# Those files stay in regressions/, and a target may be listed here again.)
set(ORCHARD_FUZZ_NO_SMOKE)

# Every fuzz binary: `cmake --build . --target orchard_fuzz_targets`.
add_custom_target(orchard_fuzz_targets)
add_library(orchard_fuzz_common OBJECT fuzz_common.cpp)
target_link_libraries(orchard_fuzz_common PUBLIC orchard_core)

foreach(_t IN LISTS ORCHARD_FUZZ_TARGETS)
  add_executable(fuzz_${_t} fuzz_${_t}.cpp)
  add_dependencies(orchard_fuzz_targets fuzz_${_t})
  target_link_libraries(fuzz_${_t} PRIVATE orchard_fuzz_common orchard_core orchard_warnings)
  target_compile_options(fuzz_${_t} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(fuzz_${_t} PRIVATE -fsanitize=fuzzer)
  add_test(NAME fuzz_${_t}_regressions
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_run.sh regressions $<TARGET_FILE:fuzz_${_t}>
            ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${_t})
  set_tests_properties(fuzz_${_t}_regressions PROPERTIES LABELS "fuzz")
  if(NOT _t IN_LIST ORCHARD_FUZZ_NO_SMOKE)
    add_test(NAME fuzz_${_t}_smoke
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_run.sh smoke $<TARGET_FILE:fuzz_${_t}>
              ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${_t} ${CMAKE_CURRENT_BINARY_DIR}/runs/${_t})
    set_tests_properties(fuzz_${_t}_smoke PROPERTIES LABELS "fuzz" TIMEOUT 300
      ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
  endif()
  set_tests_properties(fuzz_${_t}_regressions PROPERTIES TIMEOUT 120
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
endforeach()

# Writes the seed corpora (see make_seeds.cpp); not run by the tests.
add_executable(orchard_fuzz_seeds make_seeds.cpp)
target_link_libraries(orchard_fuzz_seeds PRIVATE orchard_core orchard_warnings)
