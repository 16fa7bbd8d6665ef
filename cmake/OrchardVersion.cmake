# Records the git commit for provenance in results and exports.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY "${CMAKE_SOURCE_DIR}" OUTPUT_VARIABLE ORCHARD_GIT_COMMIT
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT ORCHARD_GIT_COMMIT)
  set(ORCHARD_GIT_COMMIT "unknown")
endif()
