// src/util/module_loader.cpp: where modules are, and dlopen.
#include "src/util/module_loader.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>

#ifndef QJULIA_MODULES_FROM_BIN
#define QJULIA_MODULES_FROM_BIN "../lib/qjulia"
#endif

namespace qjulia::util {

namespace {

std::filesystem::path executableFolder() {
    std::error_code error;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
    return error ? std::filesystem::current_path(error) : exe.parent_path();
}

}  // namespace

std::string modulePath(const char* file, const char* environmentVariable) {
    if (const char* set = std::getenv(environmentVariable); set && *set) return set;
    const std::filesystem::path folder = executableFolder();
    std::error_code error;
    const std::filesystem::path beside = folder / file;
    if (std::filesystem::exists(beside, error)) return beside.string();
    return (folder / QJULIA_MODULES_FROM_BIN / file).lexically_normal().string();
}

void* openModuleSymbol(const std::string& path, const char* symbol, std::string* error) {
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
        const char* why = ::dlerror();
        *error = why ? why : path + ": cannot be opened";
        return nullptr;
    }
    void* entry = ::dlsym(handle, symbol);
    if (!entry) *error = path + " has no " + symbol;
    return entry;
}

}  // namespace qjulia::util
