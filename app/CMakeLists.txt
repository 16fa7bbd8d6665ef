file(GLOB ORCHARD_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp")
if(ORCHARD_CLI_SOURCES)
  add_executable(orchardlab-cli ${ORCHARD_CLI_SOURCES})
  target_link_libraries(orchardlab-cli PRIVATE orchard_core CLI11::CLI11 orchard_warnings)
endif()

# The GUI, when the widgets library is built (ORCHARD_BUILD_GUI).
if(TARGET orchard_widgets)
  add_executable(orchardlab gui/main.cpp gui/main_window.cpp)
  set_target_properties(orchardlab PROPERTIES AUTOMOC ON)
  target_link_libraries(orchardlab PRIVATE orchard_widgets orchard_warnings)
endif()
