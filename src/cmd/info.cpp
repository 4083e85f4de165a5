// src/cmd/info.cpp: `qjulia info`: what this build and this machine offer.
#include <OpenEXR/OpenEXRConfig.h>
#include <fmt/format.h>
#include <jconfig.h>  // the version of the libjpeg-turbo the JPEG and TIFF module is built with
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/version.h>
#include <png.h>
#include <qjulia/kernels.h>
#include <tiffvers.h>

#include <filesystem>

#include "hwy/highway.h"
#include "src/cmd/commands.h"
#include "src/cmd/console.h"
#include "src/embree/device.h"
#include "src/explore/http.h"
#include "src/io/jpeg_tiff_module.h"
#include "src/io/oiio_module.h"
#include "src/io/zip_deflate.h"

namespace qjulia::cmd {

namespace {

std::string join(const std::vector<std::string>& items) {
    std::string out;
    for (const std::string& item : items) out += (out.empty() ? "" : " ") + item;
    return out;
}

}  // namespace

int runInfo() {
    say(stdout, "qjulia {}\n", QJULIA_VERSION);

    std::vector<std::string> simd;
    for (Kernel k : availableSimdKernels()) simd.push_back(kernelName(k));
    say(stdout, "SIMD targets compiled in and supported by this CPU (Highway {}.{}.{}): {}\n",
        HWY_MAJOR, HWY_MINOR, HWY_PATCH, join(simd));
    say(stdout, "Kernels: {} (auto = {})\n", join(availableKernelNames()),
        kernelName(bestSimdKernel()));
    say(stdout,
        "Formulas: julia and mandelbrot, powers 2, 3 and any real >= 2; float and double\n");

    try {
        embree::Device device;
        say(stdout, "Embree {}\n", device.version());
    } catch (const qjulia::EmbreeError& e) {
        say(stdout, "Embree: unavailable ({})\n", e.what());
    }
    // Without loading them: loading OpenImageIO is most of a second (src/io/oiio_module.h).
    std::error_code error;
    auto presence = [&](const std::string& path) {
        return std::filesystem::is_regular_file(path, error) ? "present" : "missing";
    };
    say(stdout, "OpenEXR {} for EXR (ZIP through {}), libpng {} for PNG\n", OPENEXR_VERSION_STRING,
        io::zipDeflater(), PNG_LIBPNG_VER_STRING);
    const std::string jpegTiff = io::jpegTiffModulePath();
    constexpr int jpegVersion = LIBJPEG_TURBO_VERSION_NUMBER;  // 2001005 for 2.1.5
    say(stdout,
        "libjpeg-turbo {}.{}.{} for JPEG, libtiff {}.{}.{} for TIFF, loaded when first used: {} "
        "({})\n",
        jpegVersion / 1000000, jpegVersion / 1000 % 1000, jpegVersion % 1000, TIFFLIB_MAJOR_VERSION,
        TIFFLIB_MINOR_VERSION, TIFFLIB_MICRO_VERSION, jpegTiff, presence(jpegTiff));
    const std::string oiio = io::oiioModulePath();
    say(stdout, "OpenImageIO {} for contact sheets, loaded when first used: {} ({})\n",
        QJULIA_OIIO_VERSION, oiio, presence(oiio));
    const std::string http = explore::httpModulePath();
    say(stdout, "cpp-httplib {} for qjulia explore, loaded when first used: {} ({})\n",
        QJULIA_HTTPLIB_VERSION, http, presence(http));
    say(stdout, "oneTBB {} (interface {}), {} hardware threads\n", TBB_runtime_version(),
        TBB_runtime_interface_version(), tbb::info::default_concurrency());
    return kOk;
}

}  // namespace qjulia::cmd
