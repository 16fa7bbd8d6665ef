#pragma once
// Limits every reader checks before it trusts a file: the file must be a
// regular file (a FIFO would block the reader forever, a device would stream
// without end, a directory is a user's slip), and what a header declares must
// fit both the bytes the file holds and a memory budget, so a tiny file that
// claims 200 million points is refused at once instead of after gigabytes.
#include <cstdint>
#include <string>

namespace orchard {

// Throws IoError(path, ...) unless path names an existing regular file (a
// symlink to one is fine): "cannot open file: No such file or directory",
// "it is a directory", "it is a FIFO (named pipe), not a file", ...
void requireRegularFile(const std::string& path);

// Bytes a single reader may allocate for one file. Default: half of the
// smaller of the machine's physical memory and the process's address-space
// limit (ulimit -v). ORCHARDLAB_MEMORY_BUDGET overrides it: a byte count with
// an optional K, M or G suffix ("2G"); an unreadable value is ignored.
std::uint64_t readerMemoryBudget();

// Throws IoError when `bytes` exceeds readerMemoryBudget(), naming `what`
// (e.g. "200000000 points") and both sizes in MB.
void checkReaderAllocation(const std::string& path, std::uint64_t bytes, const std::string& what);

}  // namespace orchard
