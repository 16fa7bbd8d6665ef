# The command table lives in a library, so that a test binary can register a
# pipeline of its own and run the very same command line.
file(GLOB ORCHARD_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp")
list(REMOVE_ITEM ORCHARD_CLI_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp")
add_library(orchard_cli STATIC ${ORCHARD_CLI_SOURCES})
target_include_directories(orchard_cli PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/cli")
target_link_libraries(orchard_cli PUBLIC orchard_core CLI11::CLI11 PRIVATE orchard_warnings)
add_executable(orchardlab-cli cli/main.cpp)
target_link_libraries(orchardlab-cli PRIVATE orchard_cli orchard_warnings)

# The GUI, when the widgets library is built (ORCHARD_BUILD_GUI).
if(TARGET orchard_widgets)
  add_executable(orchardlab gui/main.cpp)
  set_target_properties(orchardlab PROPERTIES AUTOMOC ON)
  target_link_libraries(orchardlab PRIVATE orchard_widgets orchard_warnings)
endif()
