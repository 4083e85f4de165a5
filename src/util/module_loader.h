// src/util/module_loader.h: finding and opening qjulia's run-time modules (libqjulia_*.so).
//
// A library that only some commands use, and that is costly to load or pulls in many others,
// is built into a module of ours that the first command needing it opens with dlopen: the JPEG
// and TIFF module (src/io/jpeg_tiff_module.h), the OpenImageIO module (src/io/oiio_module.h)
// and the HTTP server's (src/explore/http.h). Each
// module exports one symbol, a function returning its table of entry points, whose first member
// is the interface version the executable checks.
#pragma once

#include <qjulia/error.h>

#include <mutex>
#include <string>

namespace qjulia::util {

// Where a module is loaded from: $environmentVariable when set, else `file` beside the
// executable (a build folder), else the installed lib/qjulia folder relative to it.
std::string modulePath(const char* file, const char* environmentVariable);

// Opens the module at `path` and returns its exported `symbol`; null, with *error saying why,
// when either fails. The module stays loaded for the life of the process.
void* openModuleSymbol(const std::string& path, const char* symbol, std::string* error);

// What a module is, for its loader and its messages.
struct ModuleNames {
    const char* symbol;    // the exported function that returns the module's table
    const char* name;      // "OpenImageIO module"
    const char* neededBy;  // "qjulia explore needs", "JPEG and TIFF images need"
    const char* hint;      // how to point at it: "set QJULIA_HTTP_MODULE to ..."
};

// The module at `path`'s table, whose first member, `interface`, must be `expected`: a module
// from another build is refused instead of misread. Throws IoError saying where it looked and
// why it could not load the module.
template <class Table>
const Table& openModule(const std::string& path, const ModuleNames& names, int expected) {
    std::string why;
    using Entry = const Table* (*)();
    const auto entry = reinterpret_cast<Entry>(openModuleSymbol(path, names.symbol, &why));
    if (!entry)
        throw IoError(std::string(names.neededBy) + " qjulia's " + names.name +
                      ", which did not load: " + why + " (" + names.hint + ")");
    const Table* table = entry();
    if (!table || table->interface != expected)
        throw IoError(path + " is not this qjulia's " + names.name + " (interface " +
                      std::to_string(table ? table->interface : -1) + ", expected " +
                      std::to_string(expected) + "): install the module built with this qjulia");
    return *table;
}

// openModule's table, opened by the first call for this Table. A failed load is retried by the
// next call, which throws again with its reason.
template <class Table>
const Table& openModuleOnce(const std::string& path, const ModuleNames& names, int expected) {
    static std::mutex mutex;
    static const Table* table = nullptr;
    std::lock_guard lock(mutex);
    if (!table) table = &openModule<Table>(path, names, expected);
    return *table;
}

}  // namespace qjulia::util
