// src/cmd/input_errors.h: the one place that maps bad input to its message and exit code 2.
#pragma once

#include <fmt/format.h>
#include <qjulia/error.h>

#include <functional>
#include <stdexcept>
#include <string>

#include "src/cmd/commands.h"
#include "src/cmd/console.h"
#include "src/scene/scene_loader.h"

namespace qjulia::cmd {

// Runs `read` (reading and checking a command's input) and returns kOk, or prints the error and
// returns kBadInput: a scene error with its location, a bad flag or extension, the kernels' own
// parameter checks, or a scene file that cannot be read.
inline int readInput(const std::string& scenePath, const std::function<void()>& read) {
    try {
        read();
        return kOk;
    } catch (const qjulia::SceneError& e) {
        say(stderr, "qjulia: error: {}\n", e.what());
    } catch (const std::invalid_argument& e) {
        say(stderr, "qjulia: error: {}\n", e.what());
    } catch (const MathError& e) {
        say(stderr, "qjulia: error: {}: {}\n", scenePath, e.what());
    } catch (const std::runtime_error& e) {  // the scene file cannot be read
        say(stderr, "qjulia: error: {}\n", e.what());
    }
    return kBadInput;
}

}  // namespace qjulia::cmd
