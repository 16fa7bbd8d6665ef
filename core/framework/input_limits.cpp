#include "framework/input_limits.h"

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "framework/errors.h"

namespace orchard {
namespace {

const char* kindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "it is a directory";
  if (S_ISFIFO(mode)) return "it is a FIFO (named pipe), not a file";
  if (S_ISCHR(mode)) return "it is a character device, not a file";
  if (S_ISBLK(mode)) return "it is a block device, not a file";
  if (S_ISSOCK(mode)) return "it is a socket, not a file";
  return "it is not a regular file";
}

std::uint64_t parseBytes(const char* text) {
  if (!text || !*text) return 0;
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(text, &end, 10);
  if (errno != 0 || end == text || text[0] == '-') return 0;
  std::uint64_t unit = 1;
  if (*end == 'K' || *end == 'k') unit = 1ull << 10;
  else if (*end == 'M' || *end == 'm') unit = 1ull << 20;
  else if (*end == 'G' || *end == 'g') unit = 1ull << 30;
  else if (*end != '\0') return 0;
  if (unit != 1 && end[1] != '\0') return 0;
  return v > ~0ull / unit ? ~0ull : v * unit;
}

std::string megabytes(std::uint64_t bytes) { return std::to_string((bytes + (1u << 20) - 1) >> 20) + " MB"; }

}  // namespace

void requireRegularFile(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw IoError(path, std::string("cannot open file: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw IoError(path, std::string("cannot open file: ") + kindOf(st.st_mode));
  if (::access(path.c_str(), R_OK) != 0)
    throw IoError(path, std::string("cannot open file: ") + std::strerror(errno));
}

std::uint64_t readerMemoryBudget() {
  if (const std::uint64_t set = parseBytes(std::getenv("ORCHARDLAB_MEMORY_BUDGET"))) return set;
  std::uint64_t limit = ~0ull;
  const long pages = ::sysconf(_SC_PHYS_PAGES), pageSize = ::sysconf(_SC_PAGESIZE);
  if (pages > 0 && pageSize > 0) limit = static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(pageSize);
  struct rlimit as {};
  if (::getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY)
    limit = std::min<std::uint64_t>(limit, as.rlim_cur);
  return limit / 2;
}

void checkReaderAllocation(const std::string& path, std::uint64_t bytes, const std::string& what) {
  const std::uint64_t budget = readerMemoryBudget();
  if (bytes > budget)
    throw IoError(path, "refused: " + what + " would need " + megabytes(bytes) + " of memory, more than the " +
                            megabytes(budget) + " a reader may use (set ORCHARDLAB_MEMORY_BUDGET to raise it)");
}

}  // namespace orchard
