// src/explore/saves.h: files the page saves, only into the save folder, never over another.
#pragma once

#include <string>

namespace qjulia::explore {

// A file name made of what the user typed: letters, digits, '-', '_' and inner dots kept, any
// other run of characters one '-', no leading dot or dash, at most 64 characters, without an
// extension of `extension` (".toml") the user may have typed; "view" when nothing is left.
std::string sanitizedStem(const std::string& requested, const std::string& extension);

// folder/stem + extension, or stem-2, stem-3, ... when that exists: saving never replaces a
// file.
std::string freshPath(const std::string& folder, const std::string& stem,
                      const std::string& extension);

// Writes `text` to a fresh file of `folder` named after `requested` (a temporary name, then
// renamed into place) and returns its path. Throws IoError when it cannot.
std::string saveText(const std::string& folder, const std::string& requested,
                     const std::string& extension, const std::string& text);

}  // namespace qjulia::explore
