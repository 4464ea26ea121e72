#include "commands.hpp"

namespace primgrasp::cli {

// Not written yet: the subcommand is registered by the issue that builds it.
void add_plan_commands(CLI::App& /*app*/) {}

}  // namespace primgrasp::cli
