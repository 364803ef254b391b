#pragma once
// One coordinator per campaign store. Two coordinators on one store would each dispatch its
// queue and commit the same jobs' results, so the second is refused at start. The lock is the
// kernel's (flock on DIR/coordinator.lock), held for the coordinator's lifetime and released
// by the kernel however the process ends, SIGKILL included: a stale lock file never blocks a
// restart. The file holds the holder's pid, host and start time for the refusal's message.

#include <filesystem>
#include <string>

namespace tcopt::coordinator {

class StoreLock {
 public:
  /// Takes the lock of the store in `directory` (which must exist). Throws StoreError naming
  /// the other coordinator's pid, host and start time when one holds it, and naming the file
  /// when it cannot be opened or locked.
  explicit StoreLock(const std::filesystem::path& directory);
  ~StoreLock();
  StoreLock(const StoreLock&) = delete;
  StoreLock& operator=(const StoreLock&) = delete;

  /// DIR/coordinator.lock.
  static std::filesystem::path file(const std::filesystem::path& directory);

 private:
  int fd_ = -1;
};

}  // namespace tcopt::coordinator
