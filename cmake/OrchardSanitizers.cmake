# Sanitizer and fuzzing builds (see README, "Fuzzing and sanitizers").
#   ORCHARD_SANITIZE  every target in this build directory is compiled and linked
#                     with AddressSanitizer + UndefinedBehaviorSanitizer; the first
#                     undefined behaviour aborts (no recovery), so tests fail on it.
#   ORCHARD_TSAN      every target is compiled and linked with ThreadSanitizer
#                     (not together with ORCHARD_SANITIZE: the runtimes exclude
#                     each other). .ci/tsan runs it; Debian's Qt, OpenCV and
#                     TBB are not instrumented (see .ci/tsan and the README).
#   ORCHARD_FUZZ      builds the libFuzzer targets of tests/fuzz (clang only);
#                     orchard_core gets coverage instrumentation (fuzzer-no-link,
#                     orchard_fuzz_instrument below) so the fuzzer is guided by
#                     the readers' branches, not only by the fuzz drivers'.
option(ORCHARD_SANITIZE "Build everything with -fsanitize=address,undefined" OFF)
option(ORCHARD_TSAN "Build everything with -fsanitize=thread" OFF)
option(ORCHARD_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)

if(ORCHARD_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang|GNU")
    message(FATAL_ERROR "ORCHARD_SANITIZE needs clang or gcc, not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  set(_orchard_san -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_compile_options(${_orchard_san})
  add_link_options(${_orchard_san})
  message(STATUS "OrchardLab: ASan + UBSan on every target")
endif()

if(ORCHARD_TSAN)
  if(ORCHARD_SANITIZE)
    message(FATAL_ERROR "ORCHARD_TSAN and ORCHARD_SANITIZE exclude each other: use two build directories")
  endif()
  set(_orchard_tsan -fsanitize=thread -fno-omit-frame-pointer)
  add_compile_options(${_orchard_tsan})
  add_link_options(${_orchard_tsan})
  message(STATUS "OrchardLab: ThreadSanitizer on every target")
endif()

if(ORCHARD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ORCHARD_FUZZ needs clang (libFuzzer): configure a fresh build directory with "
                        "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ "
                        "(this one uses ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER})")
  endif()
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
  check_cxx_source_compiles("
    #include <cstddef>
    #include <cstdint>
    extern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }"
    ORCHARD_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_FLAGS)
  if(NOT ORCHARD_HAVE_LIBFUZZER)
    message(FATAL_ERROR "ORCHARD_FUZZ: clang cannot link -fsanitize=fuzzer; install libclang-rt-14-dev "
                        "(Debian 12: apt-get install clang libclang-rt-14-dev)")
  endif()
  message(STATUS "OrchardLab: libFuzzer targets in tests/fuzz")
endif()

# Coverage instrumentation of a library the fuzz targets exercise. Without the
# sanitizers, every binary linking it needs the coverage callbacks, which the
# sanitizer runtimes (or libFuzzer) provide: link fuzzer-no-link everywhere then.
function(orchard_fuzz_instrument target)
  if(ORCHARD_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
    target_link_options(${target} INTERFACE -fsanitize=fuzzer-no-link)
  endif()
endfunction()
