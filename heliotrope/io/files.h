#pragma once
/// Reading the files heliotrope is handed (a configuration, a campaign's cases.csv) without
/// trusting what they are: only a regular file is read; a folder, a FIFO, a device or a
/// socket in its place is refused at once (opening never blocks), and a file larger than
/// the caller's bound is refused before it is read.

#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>

namespace heliotrope::io {

/// A file that cannot be read; the message is one line, "PATH: REASON", the reason being
/// the OS's ("cannot open it: No such file or directory"), what the path is instead of a
/// regular file ("it is a FIFO (named pipe), not a regular file"), or its size.
class FileError : public std::runtime_error {
 public:
  FileError(const std::string& path, const std::string& reason, std::size_t too_big_bytes = 0);
  const std::string& reason() const { return reason_; }
  /// [bytes] the size of a file refused as too big (at least the bound plus one); else 0.
  std::size_t too_big_bytes() const { return too_big_bytes_; }

 private:
  std::string reason_;
  std::size_t too_big_bytes_;
};

/// What `path` is, following symbolic links: "" for a regular file, "missing" when nothing
/// is there, otherwise what is there instead ("a folder", "a FIFO (named pipe)", "a
/// character device", "a block device", "a socket", "an unreadable path: <reason>").
std::string DescribeNonRegular(const std::string& path);

/// The whole content of the regular file `path`. Throws FileError when it does not exist,
/// is not a regular file, cannot be read, or holds more than `max_bytes`.
std::string ReadRegularFile(const std::string& path,
                            std::size_t max_bytes = std::numeric_limits<std::size_t>::max());

/// Throws FileError unless `path` is missing or a regular file ("PATH is a folder, not a
/// regular file"), so that a command can refuse odd folder contents before it starts.
void RequireRegularOrMissing(const std::string& path);

}  // namespace heliotrope::io
