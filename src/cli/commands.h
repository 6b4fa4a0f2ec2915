#pragma once
// The snell program's subcommands. Each registers its options on the CLI11 app and
// runs when chosen; user errors travel as snell::UserError to main(), which prints
// them once and exits non-zero.
#include <CLI/CLI.hpp>

#include <functional>

#include "snell/raster/rasterizer.h"

namespace snell::cli {

// A subcommand's body, run after parsing.
using Command = std::function<int()>;

Command addRenderCommand(CLI::App& app);
Command addInfoCommand(CLI::App& app);
Command addBenchCommand(CLI::App& app);
Command addMergeCommand(CLI::App& app);  // merge_command.cpp: snell merge PART.exr... -o OUT.exr
Command addCompareShadingCommand(CLI::App& app);
Command addRasterBenchCommand(CLI::App& app);
Command addCompareFiltersCommand(CLI::App& app);  // compare_filters_command.cpp
Command addValidateCommand(CLI::App& app);        // validate_command.cpp: snell validate refraction
Command addFiguresCommand(CLI::App& app);         // figures_command.cpp: snell figures --out DIR
Command addFarmCommand(CLI::App& app);            // farm_command.cpp: snell farm slurm|status|merge

// The rasterizer's options (--shading, --interp, --sphere-resolution, --normals,
// --crease-angle, --no-shadows, --shadow-map-size, --near, --no-cull) on a subcommand.
// `given`, when not null, receives the names of those given on the command line, so that a
// command can refuse or qualify the ones without effect in its mode.
void addRasterOptions(CLI::App* sub, RasterOptions& options,
                      std::vector<std::string>* given = nullptr);

}  // namespace snell::cli
