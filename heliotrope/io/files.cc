#include "heliotrope/io/files.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "heliotrope/io/format.h"

namespace heliotrope::io {
namespace {

std::string KindName(mode_t mode) {
  if (S_ISREG(mode)) return "";
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Closes the descriptor on every way out.
struct Descriptor {
  int fd;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

FileError::FileError(const std::string& path, const std::string& reason,
                     std::size_t too_big_bytes)
    : std::runtime_error(fmt::format("{}: {}", OneLine(path), reason)),
      reason_(reason),
      too_big_bytes_(too_big_bytes) {}

std::string DescribeNonRegular(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return "missing";
    return fmt::format("an unreadable path: {}", std::strerror(errno));
  }
  return KindName(st.st_mode);
}

std::string ReadRegularFile(const std::string& path, std::size_t max_bytes) {
  const auto not_regular = [&](mode_t mode) {
    return FileError(path, fmt::format("it is {}, not a regular file", KindName(mode)));
  };
  // stat first: a socket cannot be opened at all. The open does not wait either (a FIFO
  // with no writer: O_NONBLOCK), and fstat judges what was opened.
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) throw not_regular(st.st_mode);
  const Descriptor file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY)};
  if (file.fd < 0) throw FileError(path, fmt::format("cannot open it: {}", std::strerror(errno)));
  if (::fstat(file.fd, &st) != 0)
    throw FileError(path, fmt::format("cannot read it: {}", std::strerror(errno)));
  if (!S_ISREG(st.st_mode)) throw not_regular(st.st_mode);
  const auto too_big = [&](std::size_t bytes) {
    return FileError(path, fmt::format("it is larger than {} bytes, the most that is read", max_bytes),
                     bytes);
  };
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes)
    throw too_big(static_cast<std::size_t>(st.st_size));
  std::string text;
  text.reserve(static_cast<std::size_t>(st.st_size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(file.fd, buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw FileError(path, fmt::format("cannot read it: {}", std::strerror(errno)));
    }
    if (n == 0) break;
    if (text.size() + static_cast<std::size_t>(n) > max_bytes)  // it grew since fstat
      throw too_big(text.size() + static_cast<std::size_t>(n));
    text.append(buffer, static_cast<std::size_t>(n));
  }
  return text;
}

void RequireRegularOrMissing(const std::string& path) {
  const std::string kind = DescribeNonRegular(path);
  if (!kind.empty() && kind != "missing") {
    throw FileError(path, fmt::format("it is {}, not a regular file", kind));
  }
}

}  // namespace heliotrope::io
