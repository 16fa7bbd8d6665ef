#include "fuzz_common.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

extern "C" const std::size_t orchardFuzzMaxLen;

namespace orchard::fuzz {
namespace fs = std::filesystem;

namespace {
std::string pickBase() {
  if (const char* d = std::getenv("ORCHARD_FUZZ_TMPDIR"); d && *d) return d;
  if (::access("/dev/shm", W_OK) == 0) return "/dev/shm";
  if (const char* d = std::getenv("TMPDIR"); d && *d) return d;
  return "/tmp";
}

void removeScratch() {
  std::error_code ec;
  fs::remove_all(scratchDir(), ec);
}
}  // namespace

const std::string& scratchDir() {
  // Never destroyed: removeScratch runs at exit, after static destructors may have.
  static const std::string* dir = [] {
    auto* d = new std::string(pickBase() + "/orchard-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(*d);
    std::atexit(removeScratch);
    return d;
  }();
  return *dir;
}

const std::string& writeInput(const std::uint8_t* data, std::size_t size, const std::string& name) {
  static std::string& path = *new std::string;
  path = scratchDir() + "/" + name;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();  // the harness itself is broken: make it loud
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

std::string writeHelper(const std::string& name, const std::string& content) {
  const std::string path = scratchDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

}  // namespace orchard::fuzz

// Adds -max_len=<the target's default> unless the command line sets one.
// libFuzzer calls this before it parses its flags. The readers' memory budget
// (framework/input_limits.h) is set to 256 MB unless the environment sets one:
// well under libFuzzer's 2 GB -rss_limit_mb, so a header that claims more than
// the budget must be refused by the reader's check, and an allocation the
// check lets through that exceeds libFuzzer's limit is reported as a finding.
extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
  ::setenv("ORCHARDLAB_MEMORY_BUDGET", "256M", /*overwrite=*/0);
  for (int i = 1; i < *argc; ++i)
    if (std::strncmp((*argv)[i], "-max_len=", 9) == 0) return 0;
  static std::vector<char*> args;
  static std::string maxLen = "-max_len=" + std::to_string(orchardFuzzMaxLen);
  args.assign(*argv, *argv + *argc);
  args.insert(args.begin() + 1, maxLen.data());
  args.push_back(nullptr);
  *argc += 1;
  *argv = args.data();
  return 0;
}
