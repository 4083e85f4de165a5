// src/explore/http_module.cpp: finding and opening libqjulia_http.so when explore first needs it.
#include "src/explore/http.h"
#include "src/util/module_loader.h"

namespace qjulia::explore {

std::string httpModulePath() { return util::modulePath("libqjulia_http.so", "QJULIA_HTTP_MODULE"); }

const HttpModule& httpModule() {
    const util::ModuleNames names{"qjulia_http_module", "HTTP server module",
                                  "qjulia explore needs",
                                  "set QJULIA_HTTP_MODULE to the module's path if it is elsewhere"};
    return util::openModuleOnce<HttpModule>(httpModulePath(), names, kHttpModuleInterface);
}

}  // namespace qjulia::explore
