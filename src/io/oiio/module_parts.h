// src/io/oiio/module_parts.h: the OpenImageIO module's entry point.
#pragma once

#include "src/io/oiio_module.h"

namespace qjulia::io::oiio {

bool composeContactSheet(const std::vector<SheetCell>& cells, int columns, double exposure,
                         const std::string& path, std::vector<unsigned char>* encoded,
                         std::string* error);

}  // namespace qjulia::io::oiio
