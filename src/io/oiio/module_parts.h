// src/io/oiio/module_parts.h: the OpenImageIO module's entry points, one file each.
#pragma once

#include "src/io/oiio_module.h"

namespace qjulia::io::oiio {

std::unique_ptr<DisplayImageWriter> openDisplayImage(const DisplayImageSpec& spec,
                                                     std::string* error);
ImageStamp inspect(const std::string& path);
bool composeContactSheet(const std::vector<SheetCell>& cells, int columns, double exposure,
                         const std::string& path, std::vector<unsigned char>* encoded,
                         std::string* error);

}  // namespace qjulia::io::oiio
