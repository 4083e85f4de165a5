// src/anim/contact_sheet.cpp
#include "src/anim/contact_sheet.h"

#include <qjulia/error.h>

#include <string_view>

#include "src/util/atomic_file.h"

namespace qjulia::anim {

void writeContactSheet(const std::string& path, const std::vector<SheetCell>& cells, int columns,
                       double exposure) {
    if (cells.empty()) throw IoError("contact sheet: no images");
    const io::OiioModule& oiio = io::oiioModule();
    std::vector<unsigned char> encoded;
    std::string error;
    if (!oiio.composeContactSheet(cells, columns, exposure, path, &encoded, &error))
        throw IoError(error);
    util::writeFileAtomically(
        path, std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()));
}

}  // namespace qjulia::anim
