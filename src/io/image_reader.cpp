// src/io/image_reader.cpp
#include "src/io/image_reader.h"

#include <OpenImageIO/imageio.h>

#include <vector>

namespace qjulia::io {

ImageStamp inspectImage(const std::string& path) {
    ImageStamp stamp;
    std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path);
    if (!in) {
        stamp.problem = OIIO::geterror();
        return stamp;
    }
    const OIIO::ImageSpec& spec = in->spec();
    stamp.sceneHash = spec.get_string_attribute("qjulia:sceneHash");
    stamp.frame = spec.get_int_attribute("qjulia:frame", -1);
    std::vector<float> pixels(std::size_t(spec.width) * spec.height * spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data())) {
        stamp.problem = in->geterror();
        return stamp;
    }
    stamp.complete = true;
    return stamp;
}

}  // namespace qjulia::io
