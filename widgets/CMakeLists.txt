# orchard_widgets: the Qt6 widgets of the workbench (3D cloud view, parameter
# panel, polar view, pipeline runner): common/ holds what every pipeline's
# workbench shares, <pipeline>/ one pipeline's workbench and views, and
# workbench_registry.cpp lists the workbenches. Every source below this folder
# is picked up, so a new pipeline's widgets need no edit here.
#
# VTK is used only through its OpenGL renderer, hosted in our own
# QOpenGLWidget (vtk_gl_widget.cpp): Debian builds VTK::GUISupportQt against
# Qt5, and loading Qt5 and Qt6 into one process crashes. Never link
# VTK::GUISupportQt or ${PCL_LIBRARIES} here; tests/widgets checks with ldd.
set(CMAKE_AUTOMOC ON)

file(GLOB_RECURSE ORCHARD_WIDGETS_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp" "${CMAKE_CURRENT_SOURCE_DIR}/*.h")
add_library(orchard_widgets STATIC ${ORCHARD_WIDGETS_SOURCES})
target_include_directories(orchard_widgets PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(orchard_widgets
  PUBLIC orchard_core Qt6::Widgets Qt6::OpenGLWidgets Qt6::Charts
  PRIVATE pcl_visualization pcl_common ${ORCHARD_VTK_LIBRARIES} orchard_warnings)
# PCL's imported targets carry no include directories; keep its (and VTK's)
# headers out of our warnings.
target_include_directories(orchard_widgets SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(orchard_widgets PRIVATE ${PCL_DEFINITIONS})
# VTK picks its OpenGL classes (renderer, mappers, text) through object
# factories that only register when the module's auto-init code is compiled in.
vtk_module_autoinit(TARGETS orchard_widgets MODULES ${ORCHARD_VTK_LIBRARIES})

# The same guard as orchard_core's, for Qt5: only Qt6 targets may be linked.
get_target_property(_orchard_widgets_links orchard_widgets LINK_LIBRARIES)
foreach(_lib IN LISTS _orchard_widgets_links)
  if(_lib MATCHES "^(Qt5::|Qt::|VTK::GUISupportQt)")
    message(FATAL_ERROR "orchard_widgets must not link ${_lib} (Qt5 through VTK's Qt module)")
  endif()
endforeach()
