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
  std::string output;  // what the command line sent to the pipe
};

// A shell command line; its stdout is read (redirect as the test needs).
inline CliRun runShell(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe && std::fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int status = pipe ? pclose(pipe) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// The binary with `args`; output is its stdout and stderr together.
inline CliRun runCli(const std::string& binary, const std::string& args) {
  return runShell(binary + " " + args + " 2>&1");
}

}  // namespace orchard::testing
