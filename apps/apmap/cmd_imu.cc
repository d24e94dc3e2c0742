#include "commands.h"

namespace apmap::cli {

// Not registered yet: this family's commands land with their issue.
void RegisterImuCommands(CLI::App& /*app*/, CLI::App& /*simulate*/) {}

}  // namespace apmap::cli
