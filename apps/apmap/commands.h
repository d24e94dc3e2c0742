// Registration of the apmap subcommands, one function per command family, each in its own
// cmd_<family>.cc. A command's callback throws CommandError (or a library ParseError) on
// failure; main turns that into a one-line message and a non-zero exit status.
#pragma once

#include <CLI/CLI.hpp>

namespace apmap::cli {

// track, steps (pedestrian dead reckoning; issue 2).
void RegisterTrackCommands(CLI::App& app);

// eval-track: dead reckoning against ground truth, the error model (issue 2).
void RegisterEvalTrackCommand(CLI::App& app);

// allan (issue 3).
void RegisterAllanCommand(CLI::App& app);

// calibrate idle | rotation (issue 3).
void RegisterCalibrateCommands(CLI::App& app);

// `simulate imu|ins` under the shared `simulate` command (issue 3).
void RegisterSimulateImuCommands(CLI::App& simulate);

// fit-pathloss (issue 4).
void RegisterFitPathLossCommand(CLI::App& app);

// locate (issue 4).
void RegisterLocateCommand(CLI::App& app);

// eval-aps, convert, and `simulate survey` (issue 4).
void RegisterApCommands(CLI::App& app, CLI::App& simulate);

// eval: every AP-localisation method on every data set with known positions (issue 8).
void RegisterEvalCommand(CLI::App& app);

// eval-position and position: positioning people with the AP map (issue 10).
void RegisterPositionCommands(CLI::App& app);

// serve, keys add: the crowdsourcing server (issue 11).
void RegisterServeCommands(CLI::App& app);
// position: one log through the PDR + WiFi particle filter (issue 10; called by
// RegisterPositionCommands).
void RegisterPositionWalkCommand(CLI::App& app);

// worker: re-estimation worker on the PostgreSQL store (issue 11).
void RegisterWorkerCommand(CLI::App& app);

}  // namespace apmap::cli
