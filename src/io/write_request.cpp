// src/io/write_request.cpp
#include "src/io/write_request.h"

#include <qjulia/camera.h>

namespace qjulia::io {

WriteRequest writeRequestFor(const Scene& scene) {
    WriteRequest request;
    request.fullWidth = scene.image.width;
    request.fullHeight = scene.image.height;
    if (const auto& crop = scene.image.crop) {  // the EXR's data window
        request.originX = (*crop)[0];
        request.originY = (*crop)[1];
    }
    request.aovs = scene.output.aovs;
    request.compression = scene.output.compression;
    request.cryptomatteLevels = scene.output.cryptomatteLevels;
    request.bitDepth = scene.output.bitDepth;
    request.exposure = scene.render.exposure;
    request.filmic = scene.render.filmic;
    ImageMetadata& m = request.metadata;
    m.version = QJULIA_VERSION;
    m.sceneText = scene.renderedText;
    m.sceneHash = hashText(scene.renderedText);

    const Camera camera(scene.camera, scene.image.width, scene.image.height);
    CameraMetadata c;
    c.worldToCamera = camera.worldToCamera();
    c.worldToNdc = camera.worldToNdc();
    c.orthographic = scene.camera.projection == Projection::Orthographic;
    c.fov = scene.camera.fov;
    c.viewHeight = scene.camera.height;
    c.aperture = scene.camera.aperture;
    c.focusDistance = camera.focusDistance();
    m.camera = c;

    m.matteNames.push_back(scene.fractal.name);
    for (const ObjectDesc& object : scene.objects) m.matteNames.push_back(object.name);
    return request;
}

}  // namespace qjulia::io
