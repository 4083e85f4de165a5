// src/explore/request_scene.cpp
#include "src/explore/request_scene.h"

#include <fmt/format.h>
#include <qjulia/kernels.h>

#include <vector>

#include "src/scene/scene_loader.h"

namespace qjulia::explore {

namespace {

void checkFractal(const FractalDesc& fractal, const std::string& key, const Limits& limits) {
    if (fractal.params.maxIterations > limits.maxIterations)
        throw LimitError(key + ".max_iterations",
                         fmt::format("{}.max_iterations = {} is over this server's limit of {}",
                                     key, fractal.params.maxIterations, limits.maxIterations));
}

}  // namespace

void checkLimits(const Scene& scene, const Limits& limits) {
    const long long pixels = (long long)scene.image.width * scene.image.height;
    if (pixels > limits.maxPixels)
        throw LimitError(
            "image.width",
            fmt::format("{}x{} is {} pixels, over this server's limit of {}", scene.image.width,
                        scene.image.height, pixels, limits.maxPixels));
    if (scene.image.samples > limits.maxSamples)
        throw LimitError("image.samples",
                         fmt::format("{} samples a pixel is over this server's limit of {}",
                                     scene.image.samples, limits.maxSamples));
    checkFractal(scene.fractal, "fractal", limits);
    for (std::size_t i = 0; i < scene.objects.size(); ++i)
        if (scene.objects[i].fractal)
            checkFractal(*scene.objects[i].fractal, fmt::format("object.{}", i), limits);
    if (scene.render.maxSteps > limits.maxSteps)
        throw LimitError("render.max_steps",
                         fmt::format("render.max_steps = {} is over this server's limit of {}",
                                     scene.render.maxSteps, limits.maxSteps));
    if (scene.render.aoSamples > limits.maxAoSamples)
        throw LimitError("render.ao_samples",
                         fmt::format("render.ao_samples = {} is over this server's limit of {}",
                                     scene.render.aoSamples, limits.maxAoSamples));
    for (std::size_t i = 0; i < scene.lights.size(); ++i)
        if (scene.lights[i].samples > limits.maxShadowSamples)
            throw LimitError(fmt::format("light.{}.samples", i),
                             fmt::format("light.{}.samples = {} is over this server's limit of {}",
                                         i, scene.lights[i].samples, limits.maxShadowSamples));
}

Scene requestScene(const std::string& text, const std::string& name, const std::string& folder,
                   const RequestSize& size, const Limits& limits) {
    std::vector<scene::Override> overrides;
    if (size.width > 0)
        overrides.push_back(
            {fmt::format("image.width={}", size.width), fmt::format("width={}", size.width)});
    if (size.height > 0)
        overrides.push_back(
            {fmt::format("image.height={}", size.height), fmt::format("height={}", size.height)});
    if (size.samples > 0)
        overrides.push_back({fmt::format("image.samples={}", size.samples),
                             fmt::format("samples={}", size.samples)});
    Scene scene = scene::parseScene(text, name, overrides, {folder, true});
    checkLimits(scene, limits);
    (void)prepareFractal(scene.fractal.params);  // the kernels' own checks (MathError)
    for (const ObjectDesc& object : scene.objects)
        if (object.fractal) (void)prepareFractal(object.fractal->params);
    return scene;
}

}  // namespace qjulia::explore
