#pragma once
// Shared by every fuzz target (tests/fuzz/fuzz_*.cpp). Most OrchardLab readers
// take a path, so a target writes the input bytes to a file with the right name
// and calls the reader. Expected outcome of bad input: an orchard::Error
// (IoError, ParamError). Anything else that escapes -- std::bad_alloc,
// nlohmann::json::exception, cv::Exception, std::out_of_range ... -- is a
// finding: it is not caught here, so libFuzzer reports it as a crash.
#include <cstddef>
#include <cstdint>
#include <string>

#include "framework/errors.h"

namespace orchard::fuzz {

// A per-process scratch folder, under $ORCHARD_FUZZ_TMPDIR, else /dev/shm when
// writable, else $TMPDIR, else /tmp; removed at exit.
const std::string& scratchDir();
// Writes `bytes` to scratchDir()/name (the same file every call) and returns its path.
const std::string& writeInput(const std::uint8_t* data, std::size_t size, const std::string& name);
// Writes a helper file (fixed content) into the scratch folder; returns its path.
std::string writeHelper(const std::string& name, const std::string& content);

// Runs a reader: orchard::Error is the expected way to refuse an input.
template <class Reader>
int expectOnlyOrchardErrors(Reader&& reader) {
  try {
    reader();
  } catch (const orchard::Error&) {
  }
  return 0;
}

}  // namespace orchard::fuzz

// The default -max_len of a target (libFuzzer flag), appended to its command
// line unless one is given there: define once per target.
#define ORCHARD_FUZZ_MAX_LEN(bytes) \
  extern "C" const std::size_t orchardFuzzMaxLen = (bytes)
