// src/anim/contact_sheet.cpp
#include "src/anim/contact_sheet.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <fmt/format.h>
#include <qjulia/error.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "src/util/atomic_file.h"

namespace qjulia::anim {

namespace {

constexpr int kGap = 4;  // pixels between cells

// The cell's image as 3-channel sRGB, exposed: the same look as the 8-bit previews.
OIIO::ImageBuf loadCell(const std::string& path, double exposure) {
    OIIO::ImageBuf image(path);
    if (!image.read(0, 0, true, OIIO::TypeDesc::FLOAT))
        throw IoError(fmt::format("contact sheet: cannot read {}: {}", path, image.geterror()));
    const int rgb[] = {0, 1, 2};
    OIIO::ImageBuf colour = OIIO::ImageBufAlgo::channels(image, 3, rgb);
    // Crops keep their data window; the sheet shows the whole frame.
    colour.set_origin(0, 0);
    const bool linear = std::filesystem::path(path).extension() == ".exr";
    if (linear) {
        colour = OIIO::ImageBufAlgo::mul(colour, float(exposure));
        colour = OIIO::ImageBufAlgo::colorconvert(colour, "linear", "sRGB");
    }
    return colour;
}

}  // namespace

void writeContactSheet(const std::string& path, const std::vector<SheetCell>& cells, int columns,
                       double exposure) {
    if (cells.empty()) throw IoError("contact sheet: no images");
    std::vector<OIIO::ImageBuf> images;
    int cellWidth = 0, cellHeight = 0;
    for (const SheetCell& cell : cells) {
        images.push_back(loadCell(cell.image, exposure));
        cellWidth = std::max(cellWidth, images.back().spec().width);
        cellHeight = std::max(cellHeight, images.back().spec().height);
    }
    columns = std::clamp(columns, 1, int(cells.size()));
    const int rows = (int(cells.size()) + columns - 1) / columns;
    const int fontSize = std::clamp(cellWidth / 18, 10, 24);
    const int labelHeight = fontSize + 6;
    const int width = columns * (cellWidth + kGap) + kGap;
    const int height = rows * (cellHeight + labelHeight + kGap) + kGap;

    OIIO::ImageBuf sheet(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::FLOAT));
    const float background[] = {0.12f, 0.12f, 0.13f};
    OIIO::ImageBufAlgo::fill(sheet, background);
    const float ink[] = {0.92f, 0.92f, 0.92f};
    for (std::size_t i = 0; i < cells.size(); ++i) {
        const int x = kGap + int(i % columns) * (cellWidth + kGap);
        const int y = kGap + int(i / columns) * (cellHeight + labelHeight + kGap);
        if (!OIIO::ImageBufAlgo::paste(sheet, x, y, 0, 0, images[i]))
            throw IoError("contact sheet: " + sheet.geterror());
        // A missing font must not lose the sheet: the images are what matters.
        (void)OIIO::ImageBufAlgo::render_text(sheet, x + 2, y + cellHeight + fontSize + 1,
                                              cells[i].label, fontSize, "DejaVuSans", ink);
    }

    // Encoded in memory, then written whole and checked (util::writeFileAtomically): an image
    // library writing to the file itself can miss a full disk (PNG) or end the process on it
    // (libjpeg's default error handler).
    std::vector<unsigned char> encoded;
    OIIO::Filesystem::IOVecOutput memory(encoded);
    sheet.set_write_format(OIIO::TypeDesc::UINT8);
    sheet.set_write_ioproxy(&memory);
    if (!sheet.write(path))
        throw IoError(fmt::format("cannot write {}: {}", path, sheet.geterror()));
    util::writeFileAtomically(
        path, std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()));
}

}  // namespace qjulia::anim
