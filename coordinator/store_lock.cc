#include "coordinator/store_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "common/util/utc_time.h"
#include "coordinator/sqlite_statement.h"
#include "proto/printable.h"

namespace tcopt::coordinator {
namespace {

std::string host_name() {
  char buffer[256] = {};
  if (gethostname(buffer, sizeof buffer - 1) != 0) return "an unknown host";
  return buffer;
}

/// What the holder wrote: "pid P on host H since T" (read bytes shown printable, since the
/// file is only ours by convention).
std::string holder_of(int fd) {
  char buffer[512] = {};
  const ssize_t n = pread(fd, buffer, sizeof buffer - 1, 0);
  if (n <= 0) return "a process that has not yet written its pid";
  std::string text(buffer, static_cast<std::size_t>(n));
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return proto::printable(text, 256);
}

}  // namespace

std::filesystem::path StoreLock::file(const std::filesystem::path& directory) {
  return directory / "coordinator.lock";
}

StoreLock::StoreLock(const std::filesystem::path& directory) {
  const std::string path = file(directory).string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw StoreError("campaign store: cannot open its lock file " + path + ": " +
                     std::strerror(errno));
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    const std::string holder = error == EWOULDBLOCK ? holder_of(fd_) : "";
    ::close(fd_);
    fd_ = -1;
    if (error == EWOULDBLOCK) {
      throw StoreError("campaign store " + directory.string() +
                       " is in use by another coordinator (" + holder +
                       "): stop that one first, or give this one another store");
    }
    throw StoreError("campaign store: cannot lock " + path + ": " + std::strerror(error));
  }
  const std::string holder = "pid " + std::to_string(getpid()) + " on host " + host_name() +
                             " since " + utc_now_text() + "\n";
  // Best effort: the lock itself is what keeps a second coordinator out; the text only names
  // the holder in the refusal.
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t written = ::pwrite(fd_, holder.data(), holder.size(), 0);
  }
}

StoreLock::~StoreLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock; the file stays for the next holder
}

}  // namespace tcopt::coordinator
