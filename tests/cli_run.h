#pragma once
// Running the orchardlab-cli binary from a test: exit status and everything
// it printed (stdout and stderr). Shared by the core and widget tests.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace orchard::testing {

struct CliRun {
  int status;          // exit code, -1 if it did not exit normally
  std::string output;  // stdout and stderr
};

inline CliRun runCli(const std::string& binary, const std::string& args) {
  const std::string cmd = binary + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe && std::fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int status = pipe ? pclose(pipe) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

}  // namespace orchard::testing
