// src/scene/scene_loader.h: TOML scene files -> validated Scene descriptions.
//
// TOML stays in this room. Every error is a SceneError naming file:line:column and the key, with a
// suggestion for misspelt keys; the command line maps it to exit code 2.
#pragma once

#include <qjulia/error.h>
#include <qjulia/scene.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace qjulia::scene {

// An override from the command line: `key.path=value`, the value in TOML syntax.
struct Override {
    std::string assignment;
    // What messages call it ("--width 320"); empty for --set, which messages call
    // "--set <assignment>". An empty file with only such flags is still an empty file.
    std::string origin = {};
};

// `text` as a TOML string value, quoted and escaped: for overrides built from flags.
std::string tomlString(const std::string& text);

// The text of a scene file. Throws std::runtime_error naming the file when it cannot be read.
std::string readSceneText(const std::string& path);

// Where an [[object]]'s mesh path may lead. By default a relative path is relative to the scene
// file and any file may be read. A server that parses scenes from requests (qjulia explore) sets
// `folder` and `confined`: relative paths start there, and a path that resolves (links followed)
// outside it is a scene error that reads nothing and says nothing of the file.
struct MeshAccess {
    std::string folder;  // empty: the scene file's folder
    bool confined = false;
};

// Reads and validates a scene file. Throws SceneError for any problem with the file's content or
// an override, std::runtime_error (naming the file) when it cannot be read.
Scene loadScene(const std::string& path, const std::vector<Override>& overrides = {});
// The same from text already in memory; `name` stands for the file in messages.
Scene parseScene(const std::string& text, const std::string& name,
                 const std::vector<Override>& overrides = {}, const MeshAccess& meshes = {});

// A scene's tables as JSON (toml++'s JSON form: tables are objects, [[light]] and [[object]]
// arrays of objects), for programs that edit scenes, such as qjulia explore's page. Throws
// SceneError when `text` is not TOML.
std::string sceneAsJson(const std::string& text, const std::string& name);

// The candidate closest to `word` by edit distance, if it is close enough to be a likely typo.
std::string closestMatch(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace qjulia::scene
