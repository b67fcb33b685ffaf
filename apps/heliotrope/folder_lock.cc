#include "apps/heliotrope/folder_lock.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <utility>

#include "apps/heliotrope/common.h"
#include "heliotrope/io/files.h"
#include "heliotrope/io/format.h"

namespace heliotrope::cli {

FolderLock::FolderLock(const std::string& folder, const std::string& name) {
  const std::string path = (std::filesystem::path(folder) / name).string();
  if (const std::string kind = io::DescribeNonRegular(path); !kind.empty() && kind != "missing") {
    throw UsageError(fmt::format("--out {}: {} is {}, not a regular file; remove it",
                                 io::OneLine(folder), io::OneLine(path), kind));
  }
  fd_ =
      ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK | O_NOCTTY, 0644);
  if (fd_ < 0) {
    throw UsageError(fmt::format("--out {}: cannot open its lock {}: {}", io::OneLine(folder),
                                 io::OneLine(path), std::strerror(errno)));
  }
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    throw UsageError(fmt::format("--out {}: {} is not a regular file; remove it",
                                 io::OneLine(folder), io::OneLine(path)));
  }
  struct flock whole {};
  whole.l_type = F_WRLCK;
  whole.l_whence = SEEK_SET;
  if (::fcntl(fd_, F_SETLK, &whole) != 0) {
    const int error = errno;
    struct flock holder = whole;
    const bool known =
        ::fcntl(fd_, F_GETLK, &holder) == 0 && holder.l_type != F_UNLCK && holder.l_pid > 0;
    ::close(fd_);
    fd_ = -1;
    if (error == EACCES || error == EAGAIN) {
      KeepCreatedOutputs();  // the folder is the other process's, even if this one made it
      throw UsageError(fmt::format(
          "--out {}: the folder is in use by {} (it holds {}); wait for it to end or stop it",
          io::OneLine(folder),
          known ? fmt::format("process {}", holder.l_pid) : std::string("another process"),
          io::OneLine(path)));
    }
    throw UsageError(fmt::format("--out {}: cannot lock {}: {}", io::OneLine(folder),
                                 io::OneLine(path), std::strerror(error)));
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

FolderLock::FolderLock(FolderLock&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

FolderLock& FolderLock::operator=(FolderLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

}  // namespace heliotrope::cli
