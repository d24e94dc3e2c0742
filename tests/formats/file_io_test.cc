// Input and output safety of formats/text/file_io.h: atomic writes, the output-is-an-input check,
// pipes replayed, and inputs that are not text refused before a parser reads them.
#include "apmap/formats/text/file_io.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>

#include "apmap/formats/text/parse_error.h"
#include "formats/parse_error_of.h"

namespace apmap::formats {
namespace {

namespace fs = std::filesystem;
using testing::ParseErrorOf;

// A fresh, empty folder per test.
fs::path TestFolder(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("apmap_file_io_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream all;
  all << in.rdbuf();
  return all.str();
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

std::size_t FilesIn(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++n;
  return n;
}

std::string ReadAll(std::istream& in) {
  std::ostringstream all;
  all << in.rdbuf();
  return all.str();
}

TEST(WriteFileAtomically, ReplacesTheTargetAndLeavesNoTemporaryFile) {
  const fs::path dir = TestFolder("replace");
  const fs::path target = dir / "out.csv";
  WriteText(target, "old\n");
  WriteFileAtomically(target, [](std::ostream& out) { out << "new\n"; });
  EXPECT_EQ(Slurp(target), "new\n");
  EXPECT_EQ(FilesIn(dir), 1u);
  WriteFileAtomically(dir / "fresh.csv", [](std::ostream& out) { out << "x\n"; });
  EXPECT_EQ(Slurp(dir / "fresh.csv"), "x\n");
  EXPECT_EQ(FilesIn(dir), 2u);
}

TEST(WriteFileAtomically, AFailedWriteLeavesTheOldFileIntact) {
  const fs::path dir = TestFolder("failed");
  const fs::path target = dir / "out.csv";
  WriteText(target, "old contents\n");
  EXPECT_THROW(WriteFileAtomically(target,
                                   [](std::ostream& out) {
                                     out << "half of the new";
                                     throw std::runtime_error("computation failed");
                                   }),
               std::runtime_error);
  EXPECT_EQ(Slurp(target), "old contents\n");
  EXPECT_EQ(FilesIn(dir), 1u) << "the temporary file is removed";
}

TEST(WriteFileAtomically, KeepsThePermissionsOfTheFileItReplaces) {
  const fs::path dir = TestFolder("mode");
  const fs::path target = dir / "out.csv";
  WriteText(target, "old\n");
  fs::permissions(target, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  WriteFileAtomically(target, [](std::ostream& out) { out << "new\n"; });
  EXPECT_EQ(fs::status(target).permissions(),
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
}

TEST(WriteFileAtomically, ReplacesTheTargetOfASymlinkAndKeepsTheLink) {
  const fs::path dir = TestFolder("symlink");
  WriteText(dir / "real.csv", "old\n");
  fs::create_symlink("real.csv", dir / "link.csv");
  WriteFileAtomically(dir / "link.csv", [](std::ostream& out) { out << "new\n"; });
  EXPECT_TRUE(fs::is_symlink(dir / "link.csv"));
  EXPECT_EQ(Slurp(dir / "real.csv"), "new\n");
}

TEST(WriteFileAtomically, WritesDevicesInPlace) {
  WriteFileAtomically("/dev/null", [](std::ostream& out) { out << "discarded\n"; });
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  EXPECT_THROW(WriteFileAtomically(TestFolder("dir"), [](std::ostream& out) { out << "x"; }),
               std::runtime_error);
}

TEST(CheckNoOutputIsAnInput, CatchesEverySpellingOfTheSameFile) {
  const fs::path dir = TestFolder("identity");
  const fs::path input = dir / "m.csv";
  WriteText(input, "t_s\n");
  fs::create_hard_link(input, dir / "hard.csv");
  fs::create_symlink("m.csv", dir / "soft.csv");
  WriteText(dir / "other.csv", "t_s\n");

  const auto same = CheckNoOutputIsAnInput({input}, {input});
  ASSERT_TRUE(same.has_value());
  EXPECT_NE(same->find(input.string()), std::string::npos) << *same;
  EXPECT_TRUE(CheckNoOutputIsAnInput({input}, {dir / "." / "m.csv"}).has_value());
  EXPECT_TRUE(CheckNoOutputIsAnInput({input}, {dir / "hard.csv"}).has_value());
  EXPECT_TRUE(CheckNoOutputIsAnInput({dir / "soft.csv"}, {input}).has_value());
  const auto second = CheckNoOutputIsAnInput({dir / "other.csv", input}, {"", dir / "hard.csv"});
  ASSERT_TRUE(second.has_value());
  EXPECT_NE(second->find((dir / "hard.csv").string()), std::string::npos) << *second;
  EXPECT_NE(second->find(input.string()), std::string::npos) << *second;

  EXPECT_FALSE(CheckNoOutputIsAnInput({input}, {dir / "other.csv"}).has_value());
  EXPECT_FALSE(CheckNoOutputIsAnInput({input}, {dir / "not-yet.csv", ""}).has_value());
  EXPECT_FALSE(CheckNoOutputIsAnInput({dir / "missing-input.csv"}, {input}).has_value());
}

TEST(OpenForReading, APipeReadsTheSameBytesOnEveryOpen) {
  const fs::path dir = TestFolder("fifo");
  const fs::path fifo = dir / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string text;
  for (int k = 0; k < 3000; ++k) text += std::to_string(k) + ",1.5\n";  // > 8 KiB of a buffer
  std::thread writer([&] {
    std::ofstream out(fifo, std::ios::binary);
    out << text;
  });
  std::ifstream first = OpenForReading(fifo);
  writer.join();
  std::string line;
  ASSERT_TRUE(std::getline(first, line));
  EXPECT_EQ(line, "0,1.5");
  first.close();
  // A second open (format sniffing, then reading) replays the bytes instead of finding the
  // pipe drained.
  std::ifstream second = OpenForReading(fifo);
  EXPECT_EQ(ReadAll(second), text);
}

TEST(OpenForReading, RefusesDevZeroQuickly) {
  const auto start = std::chrono::steady_clock::now();
  const std::string message = ParseErrorOf([] { OpenForReading("/dev/zero"); });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(message.rfind("/dev/zero:1: no line end in the first 1 MiB", 0), 0u) << message;
  EXPECT_LT(seconds, 0.5);
}

TEST(OpenForReading, RefusesWhatNoTextReaderCanRead) {
  const fs::path dir = TestFolder("text");
  WriteText(dir / "long.txt", std::string(kSniffBytes + 10, 'a') + "\n");
  EXPECT_NE(ParseErrorOf([&] { OpenForReading(dir / "long.txt"); }).find(":1: no line end"),
            std::string::npos);
  WriteText(dir / "mac.csv", "t_s,x\r1,2\r3,4\r");
  EXPECT_NE(ParseErrorOf([&] { OpenForReading(dir / "mac.csv"); }).find(":1: CR-only"),
            std::string::npos);
  WriteText(dir / "nul.csv", std::string("t_s,x\n1,2\n3,\0", 13) + "\n");
  EXPECT_NE(ParseErrorOf([&] { OpenForReading(dir / "nul.csv"); }).find("nul.csv:3: NUL byte"),
            std::string::npos);
  EXPECT_NE(ParseErrorOf([&] { OpenForReading(dir); }).find("is a directory"), std::string::npos);
  EXPECT_NE(ParseErrorOf([&] { OpenForReading(dir / "missing"); }).find("cannot open"),
            std::string::npos);

  // What is text stays readable: CRLF, a last line without a line end, an empty file.
  WriteText(dir / "crlf.csv", "t_s,x\r\n1,2\r\n");
  std::ifstream crlf = OpenForReading(dir / "crlf.csv");
  EXPECT_EQ(ReadAll(crlf), "t_s,x\r\n1,2\r\n");
  WriteText(dir / "one.txt", "1.5");
  std::ifstream one = OpenForReading(dir / "one.txt");
  EXPECT_EQ(ReadAll(one), "1.5");
  WriteText(dir / "empty.txt", "");
  EXPECT_EQ(ParseErrorOf([&] { OpenForReading(dir / "empty.txt"); }), "no error");
}

}  // namespace
}  // namespace apmap::formats
