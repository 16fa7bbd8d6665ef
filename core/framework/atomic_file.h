#pragma once
// Writing output files so that nothing is lost or clobbered:
//  - a regular file (or a new one) is replaced atomically: the bytes go to
//    "<path>.orchardlab-tmp", are flushed to disk and renamed over the path,
//    so a crash or a full disk leaves the previous version intact. A killed
//    run's temporary is reused (and so removed) by the next write of the same
//    path; an flock on it keeps two writers of one path apart.
//  - a symlink keeps being a symlink: its target is replaced as above.
//  - "-", /dev/stdout and /dev/stderr, FIFOs and devices are written directly
//    (renaming over /dev/null would replace the device), every write checked:
//    a full disk or a closed pipe throws.
#include <string>

namespace orchard {

// Throws IoError naming the file ("standard output" for "-") on failure.
void writeFileAtomically(const std::string& path, const std::string& contents);

// True for the names that mean the process's standard output: "-",
// /dev/stdout, /dev/fd/1, /proc/self/fd/1.
bool isStandardOutput(const std::string& path);

// Reads a whole regular file; throws IoError naming the file (also for a
// FIFO, device or directory, which would block or never end).
std::string readFile(const std::string& path);

}  // namespace orchard
