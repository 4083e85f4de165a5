// src/cmd/memory.h: --memory-limit: refuse, up front, a render whose buffers would not fit.
#pragma once

#include <qjulia/scene.h>

#include <cstddef>
#include <string>
#include <vector>

#include "src/render/renderer.h"

namespace qjulia::cmd {

// "8G", "512M", "1.5G", "65536" (bytes; K, M, G, T are powers of 1024). Throws
// std::invalid_argument naming the flag.
std::size_t parseByteSize(const std::string& text);

// 75% of the physical memory.
std::size_t defaultMemoryLimit();

// "1.2 GiB"
std::string formatBytes(double bytes);

// The worker threads a command runs with: `requested` (--threads) when set, else all oneTBB
// allows.
int workerThreads(int requested);

// What a render of `scene` holds at its peak, for --memory-limit: the process itself, `bandsHeld`
// bands of `bandRows` x width pixels (a still renders one at a time; animate holds the frame it
// renders and those waiting for its writer), per-thread scratch, the meshes and their Embree
// BVHs, and each output's stream (io::streamBytes), with the JPEG and TIFF module's libraries
// once where an output needs them. cli.memory_limit_bounds_peak_rss checks it against the
// measured peak of real renders.
double plannedBytes(const Scene& scene, const render::RenderOptions& options, int width,
                    int bandRows, int bandsHeld, const std::vector<std::string>& outputs,
                    int threads);

}  // namespace qjulia::cmd
