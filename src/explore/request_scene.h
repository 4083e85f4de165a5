// src/explore/request_scene.h: scenes that arrive in requests, read and bounded.
//
// A request's scene is TOML, as a scene file is. It is read with the opened scene's folder as
// the only place meshes may come from, at the size and samples the request asks for, and
// refused when it asks for more work than the server's limits allow, so that one request cannot
// occupy the machine for hours.
#pragma once

#include <qjulia/scene.h>

#include <stdexcept>
#include <string>

namespace qjulia::explore {

// What one request may ask for.
struct Limits {
    long long maxPixels = 3840LL * 2160;  // width x height
    int maxSamples = 1024;                // [image] samples
    int maxIterations = 1000;             // max_iterations of each fractal
    int maxSteps = 10000;                 // [render] max_steps
    int maxShadowSamples = 64;            // a light's samples
    int maxAoSamples = 64;                // [render] ao_samples
    int maxMapSize = 1024;                // the c-plane map's side, pixels
    int maxMapIterations = 1000;
};

// A request over a limit: which scene key (or query parameter) and what the limit is.
class LimitError : public std::invalid_argument {
  public:
    LimitError(std::string key, const std::string& message)
        : std::invalid_argument(message), key_(std::move(key)) {}
    const std::string& key() const { return key_; }

  private:
    std::string key_;
};

// The size a request asks for; 0 keeps the scene's own.
struct RequestSize {
    int width = 0, height = 0, samples = 0;
};

// The scene of a request: `text` read as a scene named `name` in messages, with meshes confined
// to `folder`, at `size`. Throws SceneError (with its line, column and key), MathError for the
// kernels' own parameter checks, or LimitError.
Scene requestScene(const std::string& text, const std::string& name, const std::string& folder,
                   const RequestSize& size, const Limits& limits);

// Throws LimitError when `scene` asks for more than `limits` allow.
void checkLimits(const Scene& scene, const Limits& limits);

}  // namespace qjulia::explore
