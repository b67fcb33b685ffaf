// ReadRegularFile and RequireRegularOrMissing against what can sit at a path: a regular
// file, nothing, a folder, a FIFO with no writer (which must not block), a device.

#include "heliotrope/io/files.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "heliotrope/testing/scratch.h"

namespace heliotrope::io {
namespace {

namespace fs = std::filesystem;

fs::path Scratch() {
  static const heliotrope::testing::ScratchFolder dir("files");
  return dir.path();
}

void ExpectRefused(const std::string& path, const std::string& mention) {
  try {
    ReadRegularFile(path, 1024);
    ADD_FAILURE() << path << " was read";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find(mention), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(FilesTest, ReadsARegularFileWhole) {
  const fs::path file = Scratch() / "a.txt";
  std::ofstream(file, std::ios::binary) << std::string("one\0two\n", 8);
  EXPECT_EQ(ReadRegularFile(file.string()), std::string("one\0two\n", 8));
  EXPECT_EQ(DescribeNonRegular(file.string()), "");
  EXPECT_NO_THROW(RequireRegularOrMissing(file.string()));
}

TEST(FilesTest, RefusesAFileLargerThanTheBound) {
  const fs::path file = Scratch() / "big.txt";
  std::ofstream(file, std::ios::binary) << std::string(1025, 'x');
  ExpectRefused(file.string(), "larger than 1024 bytes");
  EXPECT_EQ(ReadRegularFile(file.string(), 1025).size(), 1025u);
}

TEST(FilesTest, RefusesWhatIsNotARegularFileAtOnce) {
  const fs::path fifo = Scratch() / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  ExpectRefused(fifo.string(), "a FIFO");  // returns: opening did not wait for a writer
  ExpectRefused(Scratch().string(), "a folder");
  ExpectRefused("/dev/zero", "a character device");
  ExpectRefused((Scratch() / "missing").string(), "No such file");
  EXPECT_EQ(DescribeNonRegular((Scratch() / "missing").string()), "missing");
  EXPECT_NO_THROW(RequireRegularOrMissing((Scratch() / "missing").string()));
  EXPECT_THROW(RequireRegularOrMissing(fifo.string()), FileError);
  EXPECT_THROW(RequireRegularOrMissing(Scratch().string()), FileError);
}

}  // namespace
}  // namespace heliotrope::io
