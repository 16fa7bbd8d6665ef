# Compiler settings shared by every target.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  # PCL headers are slow to compile on two cores: cache every object.
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

add_library(orchard_warnings INTERFACE)
target_compile_options(orchard_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
# Release code is the measured code: keep -O3 but no -march, so binaries run on any x86-64.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
# Link only the libraries a binary uses. gcc on Debian does this by default,
# clang does not: without it a clang build records libopencv_highgui (pulled
# in through OpenCV's contrib modules), which loads Debian's Qt5 into every
# binary -- the headless sanitizer build's CLI did.
add_link_options(LINKER:--as-needed)
