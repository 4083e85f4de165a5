// src/io/oiio/module.cpp: libqjulia_oiio.so's one exported symbol and the table of its entry
// points. Built without fmt: OpenImageIO bundles its own copy, and two copies in one library
// would clash.
#include <exception>
#include <string>

#include "src/io/oiio/module_parts.h"

namespace qjulia::io::oiio {

namespace {

bool composeContactSheetCaught(const std::vector<SheetCell>& cells, int columns, double exposure,
                               const std::string& path, std::vector<unsigned char>* encoded,
                               std::string* error) {
    try {
        return composeContactSheet(cells, columns, exposure, path, encoded, error);
    } catch (const std::exception& e) {
        *error = std::string("contact sheet: ") + e.what();
        return false;
    }
}

const OiioModule kModule{kOiioModuleInterface, &composeContactSheetCaught};

}  // namespace

}  // namespace qjulia::io::oiio

extern "C" __attribute__((visibility("default"))) const qjulia::io::OiioModule*
qjulia_oiio_module() {
    return &qjulia::io::oiio::kModule;
}
