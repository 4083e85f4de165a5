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

// Reads and validates a scene file. Throws SceneError for any problem with the file's content or
// an override, std::runtime_error (naming the file) when it cannot be read.
Scene loadScene(const std::string& path, const std::vector<Override>& overrides = {});
// The same from text already in memory; `name` stands for the file in messages.
Scene parseScene(const std::string& text, const std::string& name,
                 const std::vector<Override>& overrides = {});

// The candidate closest to `word` by edit distance, if it is close enough to be a likely typo.
std::string closestMatch(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace qjulia::scene
