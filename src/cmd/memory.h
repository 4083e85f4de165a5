// src/cmd/memory.h: --memory-limit: refuse, up front, a render whose buffers would not fit.
#pragma once

#include <cstddef>
#include <string>

namespace qjulia::cmd {

// "8G", "512M", "1.5G", "65536" (bytes; K, M, G, T are powers of 1024). Throws
// std::invalid_argument naming the flag.
std::size_t parseByteSize(const std::string& text);

// 75% of the physical memory.
std::size_t defaultMemoryLimit();

// "1.2 GiB"
std::string formatBytes(double bytes);

}  // namespace qjulia::cmd
