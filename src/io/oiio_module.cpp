// src/io/oiio_module.cpp: finding and opening libqjulia_oiio.so on first use.
#include "src/io/oiio_module.h"

#include <dlfcn.h>
#include <fmt/format.h>
#include <qjulia/error.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <mutex>

#ifndef QJULIA_OIIO_MODULE_FROM_BIN
#define QJULIA_OIIO_MODULE_FROM_BIN "../lib/qjulia"
#endif

namespace qjulia::io {

namespace {

constexpr const char* kModuleFile = "libqjulia_oiio.so";
std::atomic<bool> loaded{false};

std::filesystem::path executableFolder() {
    std::error_code error;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
    return error ? std::filesystem::current_path(error) : exe.parent_path();
}

const OiioModule& load() {
    const std::string path = oiioModulePath();
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
        const char* why = ::dlerror();
        throw IoError(fmt::format(
            "PNG, JPEG, TIFF and contact sheets need qjulia's OpenImageIO module, which did not "
            "load: {} (EXR needs no module; set QJULIA_OIIO_MODULE to the module's path if it "
            "is elsewhere)",
            why ? why : path));
    }
    using Entry = const OiioModule* (*)();
    auto entry = reinterpret_cast<Entry>(::dlsym(handle, "qjulia_oiio_module"));
    const OiioModule* module = entry ? entry() : nullptr;
    if (!module || module->interface != kOiioModuleInterface)
        throw IoError(fmt::format(
            "{} is not this qjulia's OpenImageIO module (interface {}, expected {}): install "
            "the module built with this qjulia",
            path, module ? module->interface : -1, kOiioModuleInterface));
    loaded.store(true);
    return *module;
}

}  // namespace

std::string oiioModulePath() {
    if (const char* set = std::getenv("QJULIA_OIIO_MODULE"); set && *set) return set;
    const std::filesystem::path folder = executableFolder();
    std::error_code error;
    const std::filesystem::path beside = folder / kModuleFile;
    if (std::filesystem::exists(beside, error)) return beside.string();
    return (folder / QJULIA_OIIO_MODULE_FROM_BIN / kModuleFile).lexically_normal().string();
}

const OiioModule& oiioModule() {
    // A failed load is retried by the next call, and throws again with its reason.
    static std::mutex mutex;
    static const OiioModule* module = nullptr;
    std::lock_guard lock(mutex);
    if (!module) module = &load();
    return *module;
}

bool oiioModuleLoaded() { return loaded.load(); }

}  // namespace qjulia::io
