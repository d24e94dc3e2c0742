// Shared pieces of the apmap command line: the error a command throws, JSON output, and a
// progress bar on stderr. The CLI is thin: it parses arguments, calls the library layers and
// prints; every exception is caught once, in main.
#pragma once

#include <CLI/CLI.hpp>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace apmap::cli {

// A failed command: main prints "apmap: <message>" on stderr and exits with exit_code.
class CommandError : public std::runtime_error {
 public:
  explicit CommandError(const std::string& message, int exit_code = 1)
      : std::runtime_error(message), exit_code_(exit_code) {}
  int exit_code() const { return exit_code_; }

 private:
  int exit_code_;
};

// Throws CommandError (exit 1) "<path>: is a directory, not a file" when path is a directory:
// the same message and status for every command (a missing file is the command's own error).
void RequireInputFile(const std::string& path);
void RequireInputFiles(const std::vector<std::string>& paths);

// The files one command reads and writes, for RefuseToOverwriteInputs (designated initializers:
// {.inputs = {...}, .outputs = {...}}). Empty strings (an option not given) are ignored.
struct CommandFiles {
  std::vector<std::string> inputs = {};
  std::vector<std::string> input_folders = {};  // every file below these is an input (data sets)
  std::vector<std::string> outputs = {};
  std::vector<std::string> plots = {};  // images, written with <plot>.dat and <plot>.gp beside them
};

// Throws CommandError (exit 2: the data is fine, the command line is not) when an output is the
// same file as an input, by file identity (formats::CheckNoOutputIsAnInput: "./m.csv", hard
// links and symlinks count). Every command calls it before it writes anything.
void RefuseToOverwriteInputs(const CommandFiles& files);

// For `apmap bogus` (or `apmap simulate bogus`): "unknown command 'bogus'; the commands of
// apmap are: track, steps, ..." when the first word that is not an option, after the
// subcommands already recognised, names no subcommand of a command that requires one; nullopt
// otherwise (CLI11 then parses as usual).
std::optional<std::string> UnknownCommandMessage(const CLI::App& app, int argc,
                                                 const char* const* argv);

// What a command was doing when memory ran out, for main's message (main is the only place
// that catches, and a bad_alloc alone does not say what was too big): "reading" /tmp/big.csv,
// with the rows read so far.
struct MemoryUse {
  std::string doing;     // "reading", "locating the APs of"
  std::string what;      // the files, or what the rows are
  std::size_t rows = 0;  // rows read or held so far (0: not counted)
};

// main's message for a std::bad_alloc: "out of memory reading /tmp/big.csv at 12345678 rows;
// split the input …", naming what was too big, or a general one when no command said what it was
// doing.
std::string OutOfMemoryMessage(const std::optional<MemoryUse>& use);

// Names what the command does while it is in scope (MemoryUse above; one at a time). The
// note stays when an exception unwinds through it, so that main can still read it.
class MemoryNote {
 public:
  MemoryNote(std::string doing, std::string what);
  ~MemoryNote();
  MemoryNote(const MemoryNote&) = delete;
  MemoryNote& operator=(const MemoryNote&) = delete;

  void Set(std::string doing, std::size_t rows);  // the next step, on rows held
  void SetRows(std::size_t rows);                 // cheap: called once a row

 private:
  int uncaught_ = 0;
};

// The note of the innermost MemoryNote alive or unwound by an exception (none when none).
const std::optional<MemoryUse>& CurrentMemoryUse();

// Prints one JSON document on stdout (for --json).
void PrintJson(const nlohmann::json& document);

// A one-line progress bar on stderr, drawn only when stderr is a terminal (so logs and tests
// stay clean) and at most ~10 times a second.
class ProgressBar {
 public:
  ProgressBar(std::string label, double total);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void Update(double done);
  void Finish();

 private:
  std::string label_;
  double total_;
  bool enabled_;
  bool finished_ = false;
  double last_draw_s_ = -1.0;
};

}  // namespace apmap::cli
