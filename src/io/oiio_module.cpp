// src/io/oiio_module.cpp: finding and opening libqjulia_oiio.so on first use.
#include "src/io/oiio_module.h"

#include <atomic>

#include "src/util/module_loader.h"

namespace qjulia::io {

namespace {

constexpr const char* kModuleFile = "libqjulia_oiio.so";
std::atomic<bool> loaded{false};

}  // namespace

std::string oiioModulePath() { return util::modulePath(kModuleFile, "QJULIA_OIIO_MODULE"); }

const OiioModule& oiioModule() {
    const util::ModuleNames names{"qjulia_oiio_module", "OpenImageIO module", "Contact sheets need",
                                  "images of every format are written without it; set "
                                  "QJULIA_OIIO_MODULE to the module's path if it is elsewhere"};
    const OiioModule& module =
        util::openModuleOnce<OiioModule>(oiioModulePath(), names, kOiioModuleInterface);
    loaded.store(true);
    return module;
}

bool oiioModuleLoaded() { return loaded.load(); }

}  // namespace qjulia::io
