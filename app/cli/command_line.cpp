// The command table: every command of orchardlab-cli, added once.
#include <CLI/CLI.hpp>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>

#include "cli_common.h"
#include "framework/errors.h"
#include "framework/provenance.h"
#include "framework/worker_threads.h"

#include <opencv2/core/utility.hpp>

namespace orchard::cli {
namespace {

// "12", "-0.5", "1e-3": a decimal number, the only form --set accepts too.
bool isDecimal(const std::string& v, bool allowSign) {
  std::size_t i = 0;
  if (i < v.size() && (v[i] == '+' || v[i] == '-')) {
    if (!allowSign && v[i] == '-') return false;
    ++i;
  }
  std::size_t digits = 0;
  while (i < v.size() && std::isdigit(static_cast<unsigned char>(v[i]))) ++i, ++digits;
  if (i < v.size() && v[i] == '.')
    for (++i; i < v.size() && std::isdigit(static_cast<unsigned char>(v[i]));) ++i, ++digits;
  if (digits == 0) return false;
  if (i < v.size() && (v[i] == 'e' || v[i] == 'E')) {
    ++i;
    if (i < v.size() && (v[i] == '+' || v[i] == '-')) ++i;
    const std::size_t exponent = i;
    while (i < v.size() && std::isdigit(static_cast<unsigned char>(v[i]))) ++i;
    if (i == exponent) return false;
  }
  return i == v.size();
}

// CLI11 reads "0x10" as 16, "1e" and "inf" as numbers, and "-5" into an
// unsigned option as 2^64 - 5. Every numeric option of every command takes
// decimal numbers only (no sign for unsigned ones), checked before CLI11
// converts them; the error names the option.
void decimalNumbersOnly(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    const std::string type = opt->get_type_name();
    const bool isUnsigned = type.rfind("UINT", 0) == 0;
    if (!isUnsigned && type.rfind("INT", 0) != 0 && type.rfind("FLOAT", 0) != 0) continue;
    opt->check(CLI::Validator(
        [isUnsigned](std::string& v) -> std::string {
          if (isDecimal(v, !isUnsigned)) return "";
          return "'" + v + "' is not a decimal number" + (isUnsigned ? " of 0 or more" : "");
        },
        "", "decimal"));
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) decimalNumbersOnly(*sub);
}

}  // namespace

int runCommandLine(int argc, char** argv) {
  CLI::App app{"OrchardLab command line: run perception pipelines, make synthetic scenes, evaluate."};
  app.require_subcommand(1);
  app.set_version_flag("--version", orchard::orchardVersion() + " (" + orchard::orchardGitCommit() + ")");
  // One option for every command, given before or after the command's name
  // (fallthrough): the stages' worker threads. Applied once parsing is done,
  // before any command runs.
  int threads = 0;
  app.add_option("--threads", threads,
                 "Worker threads the heavy stages split over (default 0: one per core); results do not depend on it")
      ->check(CLI::Range(0, 1024));
  app.fallthrough();
  app.parse_complete_callback([&threads] {
    orchard::setWorkerThreads(threads);
    cv::setNumThreads(orchard::workerThreads());  // OpenCV's own parallel loops too
  });
  addRunCommands(app);
  addToolCommands(app);
  addSynthCommands(app);
  addDatasetCommands(app);
  addBatchCommands(app);
  addBagCommands(app);
  decimalNumbersOnly(app);
  int rc = 0;
  try {
    app.parse(argc, argv);
    rc = exitCode();
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const orchard::Error& e) {
    std::cerr << "orchardlab-cli: error: " << e.what() << "\n";
    rc = 2;
  } catch (const std::exception& e) {
    std::cerr << "orchardlab-cli: error: " << e.what() << "\n";
    rc = 3;
  }
  // Results printed to a full disk or a closed pipe are lost: say so, and
  // exit non-zero, instead of exiting 0 with nothing written.
  std::cout.flush();
  if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::cerr << "orchardlab-cli: error: standard output: write failed: " << std::strerror(errno) << "\n";
    return rc != 0 ? rc : 2;
  }
  return rc;
}

}  // namespace orchard::cli
