// snell info SCENE: the scene's objects, lights, materials and plan.
#include <iostream>
#include <memory>

#include "commands.h"
#include "scene_input.h"
#include "snell/scene/plan.h"

namespace snell::cli {

Command addInfoCommand(CLI::App& app) {
    auto scenePath = std::make_shared<SceneInput>();
    CLI::App* sub = app.add_subcommand(
        "info", "Print a scene's objects, lights, materials and which stages will run");
    addSceneArgument(sub, *scenePath);
    return [scenePath] {
        const Scene scene = loadSceneOrDefault(*scenePath);
        printPlan(std::cout, scene, makePlan(scene));
        return 0;
    };
}

}  // namespace snell::cli
