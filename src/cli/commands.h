#pragma once
// The snell program's subcommands. Each registers its options on the CLI11 app and
// runs when chosen; user errors travel as snell::UserError to main(), which prints
// them once and exits non-zero.
#include <CLI/CLI.hpp>

#include <functional>

namespace snell::cli {

// A subcommand's body, run after parsing.
using Command = std::function<int()>;

Command addRenderCommand(CLI::App& app);
Command addInfoCommand(CLI::App& app);
Command addBenchCommand(CLI::App& app);

}  // namespace snell::cli
