#pragma once
// A scratch folder for a test process: <tmp>/heliotrope_<name>_<pid>, emptied when it is made
// (a folder left by an earlier process that had the same pid would otherwise leak its files
// into this run) and removed when the process exits normally.

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace heliotrope::testing {

class ScratchFolder {
 public:
  explicit ScratchFolder(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("heliotrope_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace heliotrope::testing
