// snell: a renderer for images you can trust. See `snell --help`.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <map>

#include "commands.h"
#include "snell/core/error.h"

int main(int argc, char** argv) {
    CLI::App app{
        "snell: a Whitted ray tracer, rasterizer and physics validator for refraction and "
        "shading.\n"
        "Scenes are snell JSON (docs/scene-format.md). Run `snell render` for the built-in scene."};
    app.require_subcommand(1);
    app.set_version_flag("--version", "snell 0.1.0");
    std::map<CLI::App*, snell::cli::Command> commands;
    auto add = [&](snell::cli::Command (*adder)(CLI::App&)) {
        const std::size_t before = app.get_subcommands({}).size();
        snell::cli::Command command = adder(app);
        commands[app.get_subcommands({})[before]] = std::move(command);
    };
    add(snell::cli::addRenderCommand);
    add(snell::cli::addInfoCommand);
    add(snell::cli::addBenchCommand);
    add(snell::cli::addMergeCommand);
    add(snell::cli::addCompareShadingCommand);
    add(snell::cli::addRasterBenchCommand);
    add(snell::cli::addCompareFiltersCommand);
    add(snell::cli::addValidateCommand);
    add(snell::cli::addFiguresCommand);
    add(snell::cli::addFarmCommand);
    try {
        app.parse(argc, argv);
        for (auto& [sub, command] : commands)
            if (sub->parsed()) return command();
        return 0;
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    } catch (const snell::UserError& e) {
        std::fprintf(stderr, "snell: error: %s\n", e.what());
        return 1;
    } catch (const std::exception& e) {
        // Not the user's fault, but still one clear line and no core dump.
        std::fprintf(stderr, "snell: internal error: %s\n", e.what());
        return 2;
    }
}
