// src/kernels/dispatch.h: calling one pinned Highway target through a table HWY_EXPORT built, so
// that `--kernel TARGET` runs every SIMD pass of a render on that target, not only the kernels.
#pragma once

#include <qjulia/kernels.h>

#include <cstddef>
#include <cstdint>

#include "hwy/targets.h"

namespace qjulia::kernels {

// The slot of HWY_EXPORT's table that runs `target`: Kernel::kScalar is the fallback (SCALAR or
// EMU128), anything else one HWY_TARGETS bit compiled in and supported (simdTargets()). The
// table holds one slot per dynamic target in the order of the target bits, then the fallback
// last: the index that hwy::ChosenTarget computes. (Slot 0 chooses the target on first use:
// Kernel::kAuto goes through HWY_DYNAMIC_DISPATCH instead.)
inline std::size_t dispatchSlot(int64_t target) {
    if (target == Kernel::kScalar || target == HWY_EMU128 || target == HWY_SCALAR)
        return HWY_MAX_DYNAMIC_TARGETS + 1;
    return hwy::Num0BitsBelowLS1Bit_Nonzero64(
        static_cast<uint64_t>(HWY_CHOSEN_TARGET_SHIFT(target)));
}

}  // namespace qjulia::kernels

// The function HWY_EXPORT(FUNC_NAME) compiled for `target` (a Kernel::target value).
#define QJULIA_DISPATCH(FUNC_NAME, target)  \
    ((target) == ::qjulia::Kernel::kAuto    \
         ? &HWY_DYNAMIC_DISPATCH(FUNC_NAME) \
         : HWY_DISPATCH_TABLE(FUNC_NAME)[::qjulia::kernels::dispatchSlot(target)])
