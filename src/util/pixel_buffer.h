// src/util/pixel_buffer.h: storage for frame buffers, allocated without being zeroed.
//
// A 1080p frame's buffers are tens of megabytes. Zero-filling them on one thread before the
// tiles start, and then taking a page fault for every 4 KiB of them, cost several percent of a
// frame (docs/performance.md). The tiles write every pixel of every buffer, misses included, so
// PixelBuffer leaves new elements uninitialised, and a large buffer asks the kernel for
// transparent huge pages (MADV_HUGEPAGE; a hint, ignored where they are off), so that the tiles
// fault it in, in parallel, 2 MiB at a time.
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdlib>
#include <new>
#include <utility>
#include <vector>

namespace qjulia::util {

template <typename T>
struct PixelAllocator {
    using value_type = T;
    static constexpr std::size_t kHugePage = std::size_t(2) << 20;

    PixelAllocator() = default;
    template <typename U>
    PixelAllocator(const PixelAllocator<U>&) {}

    T* allocate(std::size_t n) {
        const std::size_t bytes = n * sizeof(T);
        void* p = nullptr;
        if (bytes >= kHugePage) {
            const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
            p = std::aligned_alloc(kHugePage, rounded);
            if (p) madvise(p, rounded, MADV_HUGEPAGE);
        } else {
            p = std::malloc(bytes ? bytes : 1);
        }
        if (!p) throw std::bad_alloc();
        return static_cast<T*>(p);
    }
    void deallocate(T* p, std::size_t) { std::free(p); }

    // Default-initialisation: no zeroing for float.
    template <typename U>
    void construct(U* p) {
        ::new (static_cast<void*>(p)) U;
    }
    template <typename U, typename... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }

    template <typename U>
    bool operator==(const PixelAllocator<U>&) const {
        return true;
    }
};

using PixelBuffer = std::vector<float, PixelAllocator<float>>;

// `buffer` holds `size` elements of unspecified value, reusing its storage when it can.
inline void resizeUninitialised(PixelBuffer& buffer, std::size_t size) {
    buffer.clear();
    buffer.resize(size);
}

}  // namespace qjulia::util
