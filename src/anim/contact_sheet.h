// src/anim/contact_sheet.h: a sweep's (or an animation's) images assembled into one labelled grid.
#pragma once

#include <string>
#include <vector>

namespace qjulia::anim {

struct SheetCell {
    std::string image;  // a finished frame or variant
    std::string label;  // written under it
};

// Lays `cells` out in rows of `columns`, each image tone-mapped to sRGB with `exposure` and
// labelled, and writes the sheet atomically to `path` (any format OpenImageIO writes; the
// extension picks it). Throws std::runtime_error naming the image or the sheet on failure.
void writeContactSheet(const std::string& path, const std::vector<SheetCell>& cells, int columns,
                       double exposure = 1);

}  // namespace qjulia::anim
