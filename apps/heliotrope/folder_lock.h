#pragma once
// An exclusive hold on an output folder, so that two commands never write one folder at
// once: a POSIX advisory write lock on a file inside it, which the kernel releases when the
// process ends in any way (kill -9 included), so no stale lock is ever left to clear.

#include <string>

namespace heliotrope::cli {

class FolderLock {
 public:
  /// Locks `folder`/`name` (an empty file, created if missing).
  /// Throws UsageError at once, naming the folder and the process that holds it, when
  /// another process does, or when `name` is there but not a regular file.
  FolderLock(const std::string& folder, const std::string& name);
  ~FolderLock();
  FolderLock(FolderLock&& other) noexcept;
  FolderLock& operator=(FolderLock&& other) noexcept;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace heliotrope::cli
