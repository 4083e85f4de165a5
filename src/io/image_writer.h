// src/io/image_writer.h: framebuffers to image files, streamed in bands, atomically.
//
// The extension picks the format: .exr writes half RGBA plus the requested AOVs as float, with
// metadata, through OpenEXR (src/io/exr_file.h); .png, .jpg/.jpeg and .tif/.tiff write 8-bit sRGB
// from the exposed, clamped RGBA, PNG through libpng (src/io/png_file.h), JPEG and TIFF through
// libjpeg-turbo and libtiff in a module (src/io/jpeg_tiff_module.h), loaded the first time one is
// written. Every file is written to a temporary name in the same directory and renamed into place
// when complete, so the final name never holds a partial image.
#pragma once

#include <qjulia/error.h>

#include <array>
#include <atomic>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "src/io/image_format.h"
#include "src/util/atomic_file.h"
#include "src/util/framebuffer.h"

namespace qjulia::io {

// The camera as compositors rebuild it from an EXR (OpenEXR's standard attributes and ours).
struct CameraMetadata {
    std::array<double, 16> worldToCamera{}, worldToNdc{};  // Camera::worldToCamera(), ...
    bool orthographic = false;
    double fov = 0;            // vertical, degrees (perspective)
    double viewHeight = 0;     // world units (orthographic)
    double aperture = 0;       // thin-lens diameter; 0 = pinhole
    double focusDistance = 0;  // along the view axis
};

struct ImageMetadata {
    std::string version, sceneHash, sceneText, kernel;
    // The render's time, for EXR's qjulia:renderSeconds: known when the file opens (>= 0), or
    // none (< 0), or, with renderSecondsAtCommit, given to ImageStream::commit: an image written
    // band by band as it renders has its header written before its first band.
    double renderSeconds = 0;
    bool renderSecondsAtCommit = false;
    int frame = -1;     // an animation frame or sweep variant: qjulia:frame
    std::string label;  // what it is in its sequence ("fractal.c.x=0.25"): qjulia:label
    std::optional<CameraMetadata> camera;
    // The Cryptomatte manifest's names (the scene's fractal and objects), for the
    // "cryptomatte" AOV.
    std::vector<std::string> matteNames;
};

struct WriteRequest {
    const util::Framebuffer* framebuffer = nullptr;
    int fullWidth = 0, fullHeight = 0;  // the whole image; the framebuffer may be a crop of it
    int originX = 0, originY = 0;       // the crop's corner: the EXR data window's origin
    std::vector<std::string> aovs;      // for EXR
    std::string compression = "zip";    // for EXR
    int cryptomatteLevels = 6;          // for EXR's "cryptomatte" AOV
    int bitDepth = 8;                   // PNG and TIFF: 8 or 16
    double exposure = 1;                // for 8-bit formats
    bool filmic = false;                // 8-bit formats: the filmic curve before sRGB
    ImageMetadata metadata;
    // Checked between slices of a band: once set, write() throws Interrupted. A band of a
    // poster takes a good part of a second to compress, and SIGINT must not wait for it.
    const std::atomic<int>* cancel = nullptr;
};

// What an ImageStream for `path` holds at its peak beside the bands it is given (`width` pixels
// wide, in bands of `bandRows`), whatever the image's height: its file buffer, the band in the
// file's own form (EXR's halves; a display image's two slices of rows), the encoder's buffers
// (OpenEXR's line blocks, libjpeg's rows of blocks, a TIFF strip). For --memory-limit; the figures
// behind it are measured, docs/reliability.md.
std::size_t streamBytes(const std::string& path, const WriteRequest& request, int width,
                        int bandRows);

// Whether writing `path` loads the JPEG and TIFF module, whose libraries take
// kJpegTiffModuleBytes of resident memory once per process.
bool usesJpegTiffModule(const std::string& path);
constexpr std::size_t kJpegTiffModuleBytes = std::size_t(4) << 20;

// The whole framebuffer, at once.
void writeImage(const std::string& path, const WriteRequest& request);

// The whole framebuffer as a PNG in memory, through the same tone mapping and encoder as a .png
// file, so its pixels are those of `qjulia render` to a .png: for replies of qjulia explore,
// compressed for speed (DisplayImageSpec::fastest). request.bitDepth 8 or 16; the scene text
// and hash are embedded as in a file.
std::string encodePng(const WriteRequest& request);

// An image written band by band as it renders (scanline EXR, PNG, JPEG, TIFF), so memory stays
// O(band) for any size. The file grows under a temporary name beside `path`; commit() renames it
// into place. A stream destroyed before commit() (an error, an interruption) removes it: the
// final name never holds a partial image, and an existing file there is left as it was.
class ImageStream {
  public:
    // `request` gives everything but the pixels; width x height is the crop it will receive.
    ImageStream(const std::string& path, const WriteRequest& request, int width, int height);
    ~ImageStream();
    ImageStream(const ImageStream&) = delete;
    ImageStream& operator=(const ImageStream&) = delete;

    // Rows [y, y + band.height) of the crop, in order from the top.
    void write(const util::Framebuffer& band, int y);
    // Finishes the file and renames it into place. `renderSeconds` fills in an EXR's
    // qjulia:renderSeconds where the request's metadata asked for it at commit.
    void commit(double renderSeconds = -1);

  private:
    void abandon();
    IoError displayError() const;
    struct State;
    std::string path_;
    std::unique_ptr<util::AtomicFile> file_;
    ImageFormat format_;
    double exposure_;
    bool filmic_;
    const std::atomic<int>* cancel_;
    bool committed_ = false;
    std::unique_ptr<State> state_;
};

// From now on EXR blocks are compressed on the thread that writes (on), or on TBB's threads and
// OpenEXR's thread pool (off, as at start). On for a writer that runs beside a render already
// using every core (qjulia animate): OpenEXR's pool hands each line block over with a semaphore
// and a wake-up, which cost more CPU than the encoding.
void encodeOnWritingThread(bool on = true);

// FNV-1a, as 16 hex digits: the scene hash in image metadata.
std::string hashText(const std::string& text);

}  // namespace qjulia::io
