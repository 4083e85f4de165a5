// src/scene/sequence_loader.h: a scene file's [animation] or [sweep] -> the scenes of a sequence.
//
// A sequence is a list of items: the frames 0..frames-1 of an animation, or the variants of a
// sweep (a cartesian product or a zip of value lists). Item i's scene is the file's scene with the
// item's values applied as overrides, through the same reader and validation as a still, so an
// animated value can never get past a check that a typed one would fail. A file with neither table
// is a sequence of one frame.
#pragma once

#include <qjulia/scene.h>

#include <map>
#include <string>
#include <vector>

#include "src/scene/scene_loader.h"
#include "src/scene/track.h"

namespace qjulia::scene {

struct SourceLocation {
    std::string file;
    int line = 1, column = 1;
};

struct AnimatedTrack {
    Track track;
    SourceLocation where;  // the track's `key`
};

struct SweepAxis {
    std::string key;
    std::vector<std::vector<double>> values;
    SourceLocation where;
};

struct Sequence {
    std::string path;  // the scene file
    std::string text;  // its text
    std::vector<Override> sets;

    // ---- Animation
    int frames = 1;
    double fps = 24;
    std::vector<AnimatedTrack> tracks;

    // ---- Sweep
    bool isSweep = false;
    bool zip = false;  // zip the axes instead of taking their product
    std::vector<SweepAxis> axes;

    // Vector keys whose components a track or axis drives (fractal.c for fractal.c.x), with their
    // values in the unanimated scene.
    std::map<std::string, std::vector<double>> baseVectors;

    // Frames, or sweep variants.
    int count() const;
    // The per-axis indices of a sweep variant (the last axis varies fastest); {item} for frames.
    std::vector<int> indices(int item) const;
    // The per-axis counts of a sweep (one entry for a zip); {frames} for an animation.
    std::vector<int> shape() const;
    // "fractal.c.x=-0.25 fractal.max_iterations=12" for a sweep variant, "frame 12" otherwise.
    std::string label(int item) const;
    // The item's values as key=value assignments, after the command line's own.
    std::vector<Override> overridesFor(int item) const;
};

// Reads the file and validates its items' scenes (every item, or `validateItems` of them as
// parseSequence says). Throws SceneError (located at the offending track or sweep key for
// animated values) or std::runtime_error when the file cannot be read.
Sequence loadSequence(const std::string& path, const std::vector<Override>& sets = {},
                      int validateItems = -1);
// `validateItems` < 0 validates every item; otherwise at most that many, spread over the
// sequence ends first (the fuzzer's bound, so a million-frame input stays fast).
Sequence parseSequence(const std::string& text, const std::string& name,
                       const std::vector<Override>& sets = {}, int validateItems = -1);

// Item `item`'s scene. Throws SceneError as above.
Scene sceneFor(const Sequence& sequence, int item);

// The scene keys whose values are unit quaternions interpolated by SLERP and squad.
const std::vector<std::string>& orientationKeys();

}  // namespace qjulia::scene
