// src/io/oiio/display_writer.cpp: JPEG (8-bit) and TIFF (8- or 16-bit) through OpenImageIO,
// streamed in rows, for the module's openDisplayImage.
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <string>

#include "src/io/oiio/module_parts.h"

namespace qjulia::io::oiio {

namespace {

class OiioDisplayWriter final : public DisplayImageWriter {
  public:
    std::unique_ptr<OIIO::Filesystem::IOProxy> proxy;
    std::unique_ptr<OIIO::ImageOutput> out;
    std::string why;
    OIIO::TypeDesc type = OIIO::TypeDesc::UINT8;

    bool writeRows(int y, int rows, const unsigned char* pixels) override {
        if (out->write_scanlines(y, y + rows, 0, type, pixels)) return true;
        why = out->geterror();
        return false;
    }
    bool close() override {
        const bool ok = out->close();
        if (!ok) why = out->geterror();
        out.reset();
        proxy.reset();
        return ok;
    }
    std::string error() const override { return why; }
};

}  // namespace

std::unique_ptr<DisplayImageWriter> openDisplayImage(const DisplayImageSpec& spec,
                                                     std::string* error) {
    auto writer = std::make_unique<OiioDisplayWriter>();
    writer->out = OIIO::ImageOutput::create(spec.temporaryPath);
    if (!writer->out) {
        *error = OIIO::geterror();
        return nullptr;
    }
    if (spec.format == ImageFormat::Jpeg && spec.memory)
        writer->proxy = std::make_unique<OIIO::Filesystem::IOVecOutput>(*spec.memory);
    else if (spec.file)
        writer->proxy =
            std::make_unique<OIIO::Filesystem::IOFile>(spec.file, OIIO::Filesystem::IOProxy::Write);
    if (writer->proxy) writer->out->set_ioproxy(writer->proxy.get());

    writer->type = spec.bitDepth == 16 ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8;
    OIIO::ImageSpec image(spec.width, spec.height, spec.channels, writer->type);
    image.attribute("Software", spec.software);
    image.attribute("oiio:ColorSpace", "sRGB");
    // TIFF and JPEG keep no metadata of ours but a description: the stamp --resume checks goes
    // there (stampFromDescription reads it).
    std::string stamp = "qjulia:sceneHash=" + spec.sceneHash;
    if (spec.frame >= 0) stamp += " qjulia:frame=" + std::to_string(spec.frame);
    image.attribute("ImageDescription", stamp);
    if (!spec.label.empty()) image.attribute("qjulia:label", spec.label);
    if (spec.format == ImageFormat::Jpeg) image.attribute("CompressionQuality", 92);
    if (!writer->out->open(spec.temporaryPath, image)) {
        *error = writer->out->geterror();
        return nullptr;
    }
    return writer;
}

}  // namespace qjulia::io::oiio
