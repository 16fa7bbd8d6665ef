#pragma once
// Error types shared by every stage. Each message names the file or parameter
// key and the problem, so the CLI and GUI can show it as one line.
#include <stdexcept>
#include <string>

namespace orchard {

// Any failure caused by input the user supplied (file, parameter, calibration).
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A parameter value or preset is invalid; the message names the key.
class ParamError : public Error {
 public:
  using Error::Error;
};

// A file could not be read or written; the message names the file.
class IoError : public Error {
 public:
  IoError(const std::string& path, const std::string& problem)
      : Error(path + ": " + problem), path_(path) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Thrown by CancelToken::check() when a newer request superseded the run.
class Cancelled : public std::exception {
 public:
  const char* what() const noexcept override { return "cancelled"; }
};

}  // namespace orchard
