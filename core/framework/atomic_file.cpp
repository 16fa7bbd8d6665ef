#include "framework/atomic_file.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "framework/errors.h"
#include "framework/input_limits.h"

namespace orchard {
namespace {

std::string lastError() { return std::strerror(errno); }

// Writes everything or returns false with errno set (EINTR retried).
bool writeAll(int fd, const std::string& contents) {
  std::size_t done = 0;
  while (done < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// A stream the user pointed us at: stdout, a FIFO, a device. No temporary,
// no rename; fsync is skipped (pipes and most devices do not support it).
void writeDirectly(const std::string& path, int fd, bool ownFd, const std::string& contents) {
  const bool ok = writeAll(fd, contents);
  const std::string why = ok ? "" : lastError();
  if (ownFd && ::close(fd) != 0 && ok) throw IoError(path, "write failed: " + lastError());
  if (!ok) throw IoError(path, "write failed: " + why);
}

// The temporary beside `target`, locked by this writer. Another writer of the
// same path waits for the lock; if that writer renamed the temporary away in
// the meantime, the lock was on a file that is now the target, so start over.
int lockedTemporary(const std::string& target, const std::string& tmp) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(tmp.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0) throw IoError(target, "cannot create a temporary file: " + lastError());
    if (::flock(fd, LOCK_EX) != 0) {
      const std::string why = lastError();
      ::close(fd);
      throw IoError(target, "cannot lock the temporary file: " + why);
    }
    struct stat held {}, named {};
    if (::fstat(fd, &held) == 0 && ::lstat(tmp.c_str(), &named) == 0 && held.st_ino == named.st_ino &&
        held.st_dev == named.st_dev)
      return fd;
    ::close(fd);
  }
  throw IoError(target, "cannot claim the temporary file " + tmp);
}

void replaceAtomically(const std::string& target, const std::string& contents) {
  const std::string tmp = target + ".orchardlab-tmp";
  const int fd = lockedTemporary(target, tmp);
  const auto fail = [&](const std::string& what) {
    const std::string why = lastError();
    ::unlink(tmp.c_str());
    ::close(fd);
    throw IoError(target, what + why);
  };
  if (::ftruncate(fd, 0) != 0) fail("cannot empty the temporary file: ");
  if (!writeAll(fd, contents)) fail("write failed: ");
  ::fchmod(fd, 0644);
  if (::fsync(fd) != 0) fail("cannot flush to disk: ");
  // Renamed while the lock is held, so a waiting writer sees the swap.
  if (std::rename(tmp.c_str(), target.c_str()) != 0) fail("cannot replace the file: ");
  ::close(fd);
}

}  // namespace

bool isStandardOutput(const std::string& path) {
  return path == "-" || path == "/dev/stdout" || path == "/dev/fd/1" || path == "/proc/self/fd/1";
}

void writeFileAtomically(const std::string& path, const std::string& contents) {
  if (isStandardOutput(path)) {
    std::fflush(stdout);  // whatever was printed before comes first
    return writeDirectly("standard output", STDOUT_FILENO, false, contents);
  }
  if (path == "/dev/stderr" || path == "/dev/fd/2") return writeDirectly("standard error", STDERR_FILENO, false, contents);
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw IoError(path, "cannot write: it is a directory");
    if (!S_ISREG(st.st_mode)) {
      const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
      if (fd < 0) throw IoError(path, "cannot open for writing: " + lastError());
      return writeDirectly(path, fd, true, contents);
    }
  }
  // A symlink's target is what gets replaced (the link stays); a dangling
  // link is written through, creating its target.
  struct stat link {};
  if (::lstat(path.c_str(), &link) == 0 && S_ISLNK(link.st_mode)) {
    char resolved[PATH_MAX];
    if (::realpath(path.c_str(), resolved)) return replaceAtomically(resolved, contents);
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw IoError(path, "cannot create the symlink's target: " + lastError());
    return writeDirectly(path, fd, true, contents);
  }
  replaceAtomically(path, contents);
}

std::string readFile(const std::string& path) {
  requireRegularFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace orchard
