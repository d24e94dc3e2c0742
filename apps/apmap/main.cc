// apmap: one binary, many subcommands (see README.md for the tour).
// Exit status: 0 success, 1 bad input or failed computation, 2 bad command line.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <new>

#include "cli_common.h"
#include "commands.h"

namespace {

int Run(int argc, char** argv) {
  CLI::App app{
      "apmap: find WiFi access points from the sensors of ordinary smartphones "
      "(pedestrian dead reckoning + RSSI trilateration, Hansson & Tufvesson 2011)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "apmap 0.1.0");
  CLI::App* simulate = app.add_subcommand("simulate", "Simulate sensors, INS drift or a survey");
  simulate->require_subcommand(1);

  apmap::cli::RegisterTrackCommands(app);
  apmap::cli::RegisterEvalTrackCommand(app);
  apmap::cli::RegisterAllanCommand(app);
  apmap::cli::RegisterCalibrateCommands(app);
  apmap::cli::RegisterSimulateImuCommands(*simulate);
  apmap::cli::RegisterFitPathLossCommand(app);
  apmap::cli::RegisterLocateCommand(app);
  apmap::cli::RegisterApCommands(app, *simulate);
  apmap::cli::RegisterEvalCommand(app);
  apmap::cli::RegisterPositionCommands(app);
  apmap::cli::RegisterServeCommands(app);
  apmap::cli::RegisterWorkerCommand(app);

  if (const auto unknown = apmap::cli::UnknownCommandMessage(app, argc, argv)) {
    std::cerr << "apmap: " << *unknown << "\nRun with --help for more information.\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const apmap::cli::CommandError& e) {
    std::cerr << "apmap: " << e.what() << '\n';
    return e.exit_code();
  } catch (const std::bad_alloc&) {
    throw;  // main's message says what it means
  } catch (const std::exception& e) {
    std::cerr << "apmap: " << e.what() << '\n';
    return 1;
  }
  return 0;
}

}  // namespace

// Only here does anything catch everything (docs/architecture.md): registering the commands
// can throw too (bad_alloc, a CLI11 construction error), and nothing may escape main.
int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::bad_alloc&) {
    // What was too big, as far as the command said (cli_common.h: MemoryNote).
    std::cerr << "apmap: " << apmap::cli::OutOfMemoryMessage(apmap::cli::CurrentMemoryUse())
              << '\n';
  } catch (const std::exception& e) {
    std::cerr << "apmap: " << e.what() << '\n';
  } catch (...) {
    std::cerr << "apmap: unknown internal error\n";
  }
  return 1;
}
