#pragma once
// What several commands take alike: the scene (a file, or the built-in default scene),
// the image size and the thread count.
#include <CLI/CLI.hpp>

#include <string>

#include "snell/scene/scene.h"

namespace snell::cli {

// The scene a command reads, and how.
struct SceneInput {
    std::string path;                // empty: the built-in default scene
    bool allowExternalUris = false;  // glTF: may read files outside the file's folder
};

// Loads `input.path`, or the default scene when it is empty.
Scene loadSceneOrDefault(const SceneInput& input);

// The optional SCENE positional and --allow-external-uris.
void addSceneArgument(CLI::App* command, SceneInput& scene);
// --width and --height in pixels, described as `what` ("Image", "Panel", ...).
void addSizeOptions(CLI::App* command, int& width, int& height, const std::string& what,
                    bool showDefaults);
// --threads (0: all cores).
void addThreadsOption(CLI::App* command, int& threads);
// --texture-filter point|bilinear|footprint|trilinear|ewa (empty: each texture's own).
void addTextureFilterOption(CLI::App* command, std::string& filter);
// Applies --texture-filter to every texture of the scene; warns when no texture is in use
// (the option then has no effect).
void applyTextureFilter(Scene& scene, const std::string& filter);
// The filter named `name` (one of the five).
TextureFilter textureFilterNamed(const std::string& name);

}  // namespace snell::cli
