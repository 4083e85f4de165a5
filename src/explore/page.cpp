// src/explore/page.cpp
#include "src/explore/page.h"

namespace qjulia::explore {

namespace embedded {
std::string_view embeddedFile(std::string_view name);  // page_files.cpp, generated
}

std::string_view pageFile(std::string_view name) {
    if (name == "default.toml") return {};  // a scene, not a page file
    return embedded::embeddedFile(name);
}

std::string pageContentType(std::string_view name) {
    auto endsWith = [&](std::string_view suffix) {
        return name.size() >= suffix.size() && name.substr(name.size() - suffix.size()) == suffix;
    };
    if (endsWith(".html")) return "text/html; charset=utf-8";
    if (endsWith(".js")) return "text/javascript; charset=utf-8";
    if (endsWith(".css")) return "text/css; charset=utf-8";
    return "application/octet-stream";
}

std::string_view defaultSceneText() { return embedded::embeddedFile("default.toml"); }

}  // namespace qjulia::explore
