#pragma once
// Atomic writes: a crash or a full disk never leaves a half-written preset,
// result or annotation file behind; the previous version stays intact.
#include <string>

namespace orchard {

// Writes to "<path>.tmp-XXXX", flushes it to disk, then renames it over path.
// Throws IoError naming the file on failure.
void writeFileAtomically(const std::string& path, const std::string& contents);

// Reads a whole file; throws IoError naming the file.
std::string readFile(const std::string& path);

}  // namespace orchard
