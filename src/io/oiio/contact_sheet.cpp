// src/io/oiio/contact_sheet.cpp: a sequence's images laid out in a labelled grid and encoded, for
// the module's composeContactSheet.
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <filesystem>

#include "src/io/oiio/module_parts.h"

namespace qjulia::io::oiio {

namespace {

constexpr int kGap = 4;  // pixels between cells

// The cell's image as 3-channel sRGB, exposed: the same look as the 8-bit previews. False, with
// *error set, when it cannot be read.
bool loadCell(const std::string& path, double exposure, OIIO::ImageBuf& colour,
              std::string* error) {
    OIIO::ImageBuf image(path);
    if (!image.read(0, 0, true, OIIO::TypeDesc::FLOAT)) {
        *error = "contact sheet: cannot read " + path + ": " + image.geterror();
        return false;
    }
    const int rgb[] = {0, 1, 2};
    colour = OIIO::ImageBufAlgo::channels(image, 3, rgb);
    // Crops keep their data window; the sheet shows the whole frame.
    colour.set_origin(0, 0);
    if (std::filesystem::path(path).extension() == ".exr") {
        colour = OIIO::ImageBufAlgo::mul(colour, float(exposure));
        colour = OIIO::ImageBufAlgo::colorconvert(colour, "linear", "sRGB");
    }
    return true;
}

}  // namespace

bool composeContactSheet(const std::vector<SheetCell>& cells, int columns, double exposure,
                         const std::string& path, std::vector<unsigned char>* encoded,
                         std::string* error) {
    std::vector<OIIO::ImageBuf> images(cells.size());
    int cellWidth = 0, cellHeight = 0;
    for (std::size_t i = 0; i < cells.size(); ++i) {
        if (!loadCell(cells[i].image, exposure, images[i], error)) return false;
        cellWidth = std::max(cellWidth, images[i].spec().width);
        cellHeight = std::max(cellHeight, images[i].spec().height);
    }
    columns = std::clamp(columns, 1, std::max(1, int(cells.size())));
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
        if (!OIIO::ImageBufAlgo::paste(sheet, x, y, 0, 0, images[i])) {
            *error = "contact sheet: " + sheet.geterror();
            return false;
        }
        // A missing font must not lose the sheet: the images are what matters.
        (void)OIIO::ImageBufAlgo::render_text(sheet, x + 2, y + cellHeight + fontSize + 1,
                                              cells[i].label, fontSize, "DejaVuSans", ink);
    }

    // Into memory: the caller writes the file whole and checks the write, since an image
    // library writing to the file itself can miss a full disk (PNG) or end the process on it
    // (libjpeg's default error handler).
    OIIO::Filesystem::IOVecOutput memory(*encoded);
    sheet.set_write_format(OIIO::TypeDesc::UINT8);
    sheet.set_write_ioproxy(&memory);
    if (!sheet.write(path)) {
        *error = "cannot write " + path + ": " + sheet.geterror();
        return false;
    }
    return true;
}

}  // namespace qjulia::io::oiio
