#include "cli_common.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <utility>

#include "apmap/formats/text/file_io.h"

namespace apmap::cli {
namespace {
double NowSeconds() {
  using Clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}
}  // namespace

void RequireInputFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw CommandError(path + ": is a directory, not a file");
  }
}

void RequireInputFiles(const std::vector<std::string>& paths) {
  for (const std::string& path : paths) RequireInputFile(path);
}

void RefuseToOverwriteInputs(const CommandFiles& files) {
  std::vector<std::filesystem::path> inputs(files.inputs.begin(), files.inputs.end());
  for (const std::string& folder : files.input_folders) {
    std::error_code ec;
    if (folder.empty() || !std::filesystem::is_directory(folder, ec)) continue;
    for (auto it = std::filesystem::recursive_directory_iterator(folder, ec);
         !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
      if (it->is_regular_file(ec)) inputs.push_back(it->path());
    }
  }
  std::vector<std::filesystem::path> outputs(files.outputs.begin(), files.outputs.end());
  for (const std::string& plot : files.plots) {
    if (plot.empty()) continue;
    outputs.insert(outputs.end(), {plot, plot + ".dat", plot + ".gp"});
  }
  if (const auto message = formats::CheckNoOutputIsAnInput(inputs, outputs)) {
    throw CommandError(*message, 2);
  }
}

std::optional<std::string> UnknownCommandMessage(const CLI::App& app, int argc,
                                                 const char* const* argv) {
  const CLI::App* current = &app;
  std::string path = app.get_name().empty() ? "apmap" : app.get_name();
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word.front() == '-') return std::nullopt;
    const auto subs = current->get_subcommands([](const CLI::App*) { return true; });
    const auto it = std::find_if(subs.begin(), subs.end(),
                                 [&](const CLI::App* sub) { return sub->get_name() == word; });
    if (it != subs.end()) {
      current = *it;
      path += " " + word;
      continue;
    }
    if (subs.empty() || current->get_require_subcommand_min() == 0) return std::nullopt;
    std::string names;
    for (const CLI::App* sub : subs) names += (names.empty() ? "" : ", ") + sub->get_name();
    std::string message = "unknown command '" + word.substr(0, 40) + "'; the commands of ";
    message += path;
    message += " are: ";
    message += names;
    return message;
  }
  return std::nullopt;
}

void PrintJson(const nlohmann::json& document) { std::cout << document.dump(2) << '\n'; }

ProgressBar::ProgressBar(std::string label, double total)
    : label_(std::move(label)), total_(total), enabled_(isatty(STDERR_FILENO) == 1) {}

ProgressBar::~ProgressBar() { Finish(); }

void ProgressBar::Update(double done) {
  if (!enabled_ || finished_ || total_ <= 0.0) return;
  const double now = NowSeconds();
  if (now - last_draw_s_ < 0.1) return;
  last_draw_s_ = now;
  const double fraction = std::clamp(done / total_, 0.0, 1.0);
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(fraction * kWidth);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kWidth, '.');
  std::fprintf(stderr, "\r%s [%s] %3d%%", label_.c_str(), bar.c_str(),
               static_cast<int>(fraction * 100.0));
  std::fflush(stderr);
}

void ProgressBar::Finish() {
  if (!enabled_ || finished_) return;
  finished_ = true;
  if (last_draw_s_ >= 0.0) std::fprintf(stderr, "\r\033[K");
}

namespace {

std::optional<MemoryUse>& MemoryUseNote() {
  static std::optional<MemoryUse> note;
  return note;
}

}  // namespace

std::string OutOfMemoryMessage(const std::optional<MemoryUse>& use) {
  constexpr const char* kAdvice =
      "split the input (e.g. by floor or by site) or use a machine with more memory";
  std::string message = "out of memory";
  if (use) {
    message += ' ' + use->doing + ' ';
    message += use->what;
    if (use->rows > 0) message += " at " + std::to_string(use->rows) + " rows";
  } else {
    message += ": the input needs more memory than this machine has";
  }
  message += "; ";
  message += kAdvice;
  return message;
}

MemoryNote::MemoryNote(std::string doing, std::string what)
    : uncaught_(std::uncaught_exceptions()) {
  MemoryUseNote() = MemoryUse{std::move(doing), std::move(what), 0};
}

MemoryNote::~MemoryNote() {
  if (std::uncaught_exceptions() == uncaught_) MemoryUseNote().reset();  // not unwinding
}

void MemoryNote::Set(std::string doing, std::size_t rows) {
  MemoryUseNote()->doing = std::move(doing);
  MemoryUseNote()->rows = rows;
}

void MemoryNote::SetRows(std::size_t rows) { MemoryUseNote()->rows = rows; }

const std::optional<MemoryUse>& CurrentMemoryUse() { return MemoryUseNote(); }

}  // namespace apmap::cli
