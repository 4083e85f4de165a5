// src/anim/contact_sheet.h: a sweep's (or an animation's) images assembled into one labelled grid.
#pragma once

#include <string>
#include <vector>

#include "src/io/oiio_module.h"

namespace qjulia::anim {

using io::SheetCell;

// Lays `cells` out in rows of `columns`, each image tone-mapped to sRGB with `exposure` and
// labelled, and writes the sheet atomically to `path` (PNG, JPEG or TIFF; the extension picks
// it), through the OpenImageIO module. Throws IoError naming the image or the sheet on failure.
void writeContactSheet(const std::string& path, const std::vector<SheetCell>& cells, int columns,
                       double exposure = 1);

}  // namespace qjulia::anim
