// src/explore/page.h: the page's files and the default scene, built into the binary.
//
// src/explore/page/ holds them as plain files (HTML, CSS, JavaScript modules); the build turns
// each into bytes of page_files.cpp (cmake/EmbedFiles.cmake), so the binary serves the page
// with no files beside it and no network.
#pragma once

#include <string>
#include <string_view>

namespace qjulia::explore {

// The content of page file `name` ("index.html", "main.js", ...), or nullptr-data when there is
// none.
std::string_view pageFile(std::string_view name);

// The Content-Type of a page file, by its extension.
std::string pageContentType(std::string_view name);

// scenes/default.toml, the scene the page opens with when none is given.
std::string_view defaultSceneText();

}  // namespace qjulia::explore
