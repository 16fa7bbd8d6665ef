# Widget tests (label: widgets). Each binary runs as one ctest test: they need
# a QApplication (and for rendering an X server) before any test can even be
# listed, so gtest_discover_tests does not fit.

# Rendering: under Xvfb with Mesa, as on a desktop without a GPU.
add_executable(orchard_render_cloud_view render_cloud_view.cpp)
target_link_libraries(orchard_render_cloud_view PRIVATE orchard_widgets Qt6::Test GTest::gtest orchard_warnings)

# The fallback: QT_QPA_PLATFORM=offscreen has no GL context for widgets.
add_executable(orchard_cloud_view_offscreen test_cloud_view_offscreen.cpp)
target_link_libraries(orchard_cloud_view_offscreen PRIVATE orchard_widgets Qt6::Test GTest::gtest orchard_warnings)
add_test(NAME widgets_cloud_view_offscreen COMMAND orchard_cloud_view_offscreen)
set_tests_properties(widgets_cloud_view_offscreen PROPERTIES
  LABELS "widgets" TIMEOUT 300 ENVIRONMENT "QT_QPA_PLATFORM=offscreen")

# The other widgets' unit tests (parameter panel, polar view, runner...):
# every other test_*.cpp here, in one binary. They create their QApplication
# lazily, so listing them needs no display; they run on the offscreen platform.
file(GLOB_RECURSE ORCHARD_WIDGET_UNIT_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
list(REMOVE_ITEM ORCHARD_WIDGET_UNIT_TESTS "${CMAKE_CURRENT_SOURCE_DIR}/test_cloud_view_offscreen.cpp")
if(ORCHARD_WIDGET_UNIT_TESTS)
  # The tests' toy pipeline (tests/core/toy) shows a pipeline registered in
  # the core alone getting the GUI's generated parameter panel.
  add_executable(orchard_widgets_tests ${ORCHARD_WIDGET_UNIT_TESTS} ${PROJECT_SOURCE_DIR}/tests/core/toy/toy_pipeline.cpp)
  target_link_libraries(orchard_widgets_tests PRIVATE orchard_widgets Qt6::Test GTest::gtest_main orchard_warnings)
  if(TARGET orchardlab-cli)
    # The annotation round trip checks the GUI's exports with the CLI's eval.
    target_compile_definitions(orchard_widgets_tests PRIVATE ORCHARD_CLI="$<TARGET_FILE:orchardlab-cli>")
    add_dependencies(orchard_widgets_tests orchardlab-cli)
  endif()
  gtest_discover_tests(orchard_widgets_tests DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "widgets" ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
endif()

find_program(XVFB_RUN xvfb-run)
if(XVFB_RUN)
  add_test(NAME widgets_render_cloud_view
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:orchard_render_cloud_view>)
  # xcb explicitly: a QT_QPA_PLATFORM=offscreen left in the caller's
  # environment would otherwise turn the rendering test into a placeholder test.
  set_tests_properties(widgets_render_cloud_view PROPERTIES
    LABELS "widgets" TIMEOUT 600 ENVIRONMENT "QT_QPA_PLATFORM=xcb")
else()
  # Without Xvfb the rendering cannot be checked: skip on a workstation, but
  # fail under CI=true, where a missing package must not pass unnoticed.
  add_test(NAME widgets_render_cloud_view COMMAND sh -c
    "echo 'xvfb-run not found (Debian: apt-get install xvfb xauth)'; if [ \"$CI\" = true ]; then exit 1; fi; exit 77")
  set_tests_properties(widgets_render_cloud_view PROPERTIES LABELS "widgets" SKIP_RETURN_CODE 77)
endif()

# No binary may load Qt5: Debian's VTK Qt module would drag it in next to Qt6.
find_program(LDD_PROGRAM ldd REQUIRED)
set(_orchard_gui_binaries $<TARGET_FILE:orchard_render_cloud_view> $<TARGET_FILE:orchard_cloud_view_offscreen>)
if(TARGET orchard_widgets_tests)
  list(APPEND _orchard_gui_binaries $<TARGET_FILE:orchard_widgets_tests>)
endif()
if(TARGET orchardlab)
  list(APPEND _orchard_gui_binaries $<TARGET_FILE:orchardlab> $<TARGET_FILE:orchardlab-cli>)
endif()
add_test(NAME widgets_no_qt5 COMMAND sh -c
  "status=0; for bin in \"$@\"; do out=$(${LDD_PROGRAM} \"$bin\") || { echo \"ldd failed: $bin\"; exit 1; }; if printf '%s\\n' \"$out\" | grep -i 'libQt5'; then echo \"FAIL: $bin loads Qt5\"; status=1; else echo \"ok: $bin has no libQt5\"; fi; done; exit $status"
  ldd-check ${_orchard_gui_binaries})
set_tests_properties(widgets_no_qt5 PROPERTIES LABELS "widgets")

# `orchardlab --screenshot`: the whole window after the pipeline ran, under
# Xvfb, checked to be a window-sized, non-blank PNG.
if(TARGET orchardlab)
  add_executable(orchard_check_screenshot ${PROJECT_SOURCE_DIR}/tests/app/check_screenshot.cpp)
  target_link_libraries(orchard_check_screenshot PRIVATE ${OpenCV_LIBS})
  set(_shot "${CMAKE_CURRENT_BINARY_DIR}/orchardlab_screenshot.png")
  if(XVFB_RUN)
    add_test(NAME app_screenshot COMMAND sh -c
      "rm -f '${_shot}' && ${XVFB_RUN} -a -s '-screen 0 1920x1200x24' '$<TARGET_FILE:orchardlab>' --screenshot '${_shot}' && '$<TARGET_FILE:orchard_check_screenshot>' '${_shot}'")
    set_tests_properties(app_screenshot PROPERTIES LABELS "widgets" TIMEOUT 300 ENVIRONMENT "QT_QPA_PLATFORM=xcb")
  endif()
  # A user's sequence on a pipeline's own frame: `orchardlab-cli synth ...`
  # (ARGN) writes it into `dir`, the file `frame` switches the window to that
  # pipeline's workbench, which runs it, and tests/app/`check` looks at the
  # saved window's pixels.
  function(orchard_frame_screenshot_test name check dir frame)
    add_executable(orchard_check_${name}_screenshot ${PROJECT_SOURCE_DIR}/tests/app/${check})
    target_link_libraries(orchard_check_${name}_screenshot PRIVATE ${OpenCV_LIBS})
    if(XVFB_RUN)
      list(JOIN ARGN " " _synth)
      add_test(NAME app_screenshot_${name} COMMAND sh -c
        "rm -rf '${dir}' && mkdir -p '${dir}' && '$<TARGET_FILE:orchardlab-cli>' ${_synth} && ${XVFB_RUN} -a -s '-screen 0 1920x1200x24' '$<TARGET_FILE:orchardlab>' --screenshot '${_shot}.${name}.png' '${frame}' && '$<TARGET_FILE:orchard_check_${name}_screenshot>' '${_shot}.${name}.png'")
      set_tests_properties(app_screenshot_${name} PROPERTIES LABELS "widgets" TIMEOUT 300 ENVIRONMENT "QT_QPA_PLATFORM=xcb")
    endif()
  endfunction()
  # A stereo pair: the stereo workbench segments and matches it; the truth
  # outline and the segmented trunk must show.
  set(_pair "${CMAKE_CURRENT_BINARY_DIR}/stereo_pair")
  orchard_frame_screenshot_test(stereo check_stereo_screenshot.cpp "${_pair}" "${_pair}/stereo_s4_ref.png"
    synth stereo --seed 4 --out "'${_pair}'")
  # A depth image (..._depth.png): the convex workbench's segments and fruit
  # outlines must show.
  set(_depth "${CMAKE_CURRENT_BINARY_DIR}/convex_depth")
  orchard_frame_screenshot_test(convex check_convex_screenshot.cpp "${_depth}" "${_depth}/fruit_s4_depth.png"
    synth fruit --seed 4 --out "'${_depth}/fruit_s4_depth.png'")
  # Offscreen (no OpenGL): the app still runs the pipeline and saves the window.
  add_test(NAME app_screenshot_offscreen COMMAND sh -c
    "rm -f '${_shot}.offscreen.png' && '$<TARGET_FILE:orchardlab>' --screenshot '${_shot}.offscreen.png' && '$<TARGET_FILE:orchard_check_screenshot>' '${_shot}.offscreen.png' 100")
  set_tests_properties(app_screenshot_offscreen PROPERTIES LABELS "widgets" TIMEOUT 300
    ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
  # A frame that cannot be read: one line naming it, a non-zero exit, no hang.
  add_test(NAME app_bad_file COMMAND sh -c
    "out=$('$<TARGET_FILE:orchardlab>' --screenshot '${_shot}.bad.png' /nonexistent/frame.pcd 2>&1); rc=$?; echo \"$out\"; [ $rc -ne 0 ] && printf '%s' \"$out\" | grep -q '/nonexistent/frame.pcd'")
  set_tests_properties(app_bad_file PROPERTIES LABELS "widgets" TIMEOUT 60 ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
endif()

# A user's session with the real window under Xvfb (tests/gui): the screen's
# own pixels are checked, and the README's screenshots come from it.
add_executable(orchard_gui_session ${PROJECT_SOURCE_DIR}/tests/gui/gui_session.cpp)
target_link_libraries(orchard_gui_session PRIVATE orchard_widgets Qt6::Test GTest::gtest orchard_warnings)
if(XVFB_RUN)
  add_test(NAME widgets_gui_session
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1920x1200x24" $<TARGET_FILE:orchard_gui_session>)
  set_tests_properties(widgets_gui_session PROPERTIES LABELS "widgets" TIMEOUT 600 ENVIRONMENT "QT_QPA_PLATFORM=xcb")
endif()
