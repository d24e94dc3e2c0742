#include "commands.h"

namespace apmap::cli {

// Not registered yet: this family's commands land with their issue.
void RegisterTrackCommands(CLI::App& /*app*/) {}

}  // namespace apmap::cli
