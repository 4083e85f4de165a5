// src/io/write_request.h: what the image files of a scene need besides its pixels.
#pragma once

#include <qjulia/scene.h>

#include <string>

#include "src/io/image_writer.h"

namespace qjulia::io {

// The whole image's size, the AOVs and their encoding, the tone mapping of 8- and 16-bit files,
// and the metadata: the scene as rendered and its hash, the camera, the Cryptomatte names.
// The crop's origin comes from [image] crop; the caller adds the kernel, timings and a sequence's
// frame.
WriteRequest writeRequestFor(const Scene& scene);

}  // namespace qjulia::io
