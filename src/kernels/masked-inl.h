// src/kernels/masked-inl.h: arithmetic on the live lanes of a vector only, the others kept.
//
//   MulWhere(live, a, b, other) = live ? a * b     : other
//   AddWhere(live, a, b, other) = live ? a + b     : other
//   MulAddWhere(live, a, b, c)  = live ? a * b + c : c
//
// The kernels' lanes finish at different steps and keep their records in place, so most of a
// step's results are merged into the live lanes only. AVX-512 merges in the operation itself,
// but Highway 1.0.3 has no masked arithmetic and GCC does not fuse IfThenElse(m, Mul(a, b), a)
// into a masked multiply: it issues the multiply and a blend, one more operation on the pipes
// that bound a step. So the AVX-512 targets call the masked intrinsics, and every other target
// blends. Each form rounds exactly as its blended one (one multiply, or one fused multiply-add).
//
// Per-target include guard, as Highway's skeleton-inl.h.
#if defined(QJULIA_KERNELS_MASKED_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef QJULIA_KERNELS_MASKED_INL_H_
#undef QJULIA_KERNELS_MASKED_INL_H_
#else
#define QJULIA_KERNELS_MASKED_INL_H_
#endif

#include <type_traits>

#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace qjulia::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
// Whole 512-bit vectors, which is what the kernels' full-width tags give on these targets.
template <class V>
constexpr bool kMaskedNative =
    std::is_same_v<V, hn::Vec512<float>> || std::is_same_v<V, hn::Vec512<double>>;
#else
template <class V>
constexpr bool kMaskedNative = false;
#endif

template <class V, class M>
HWY_INLINE V MulWhere(M live, V a, V b, V other) {
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
    if constexpr (std::is_same_v<V, hn::Vec512<float>>) {
        return V{_mm512_mask_mul_ps(other.raw, live.raw, a.raw, b.raw)};
    } else if constexpr (std::is_same_v<V, hn::Vec512<double>>) {
        return V{_mm512_mask_mul_pd(other.raw, live.raw, a.raw, b.raw)};
    }
#endif
    if constexpr (!kMaskedNative<V>) return hn::IfThenElse(live, hn::Mul(a, b), other);
}

template <class V, class M>
HWY_INLINE V AddWhere(M live, V a, V b, V other) {
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
    if constexpr (std::is_same_v<V, hn::Vec512<float>>) {
        return V{_mm512_mask_add_ps(other.raw, live.raw, a.raw, b.raw)};
    } else if constexpr (std::is_same_v<V, hn::Vec512<double>>) {
        return V{_mm512_mask_add_pd(other.raw, live.raw, a.raw, b.raw)};
    }
#endif
    if constexpr (!kMaskedNative<V>) return hn::IfThenElse(live, hn::Add(a, b), other);
}

template <class V, class M>
HWY_INLINE V MulAddWhere(M live, V a, V b, V c) {
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
    if constexpr (std::is_same_v<V, hn::Vec512<float>>) {
        return V{_mm512_mask3_fmadd_ps(a.raw, b.raw, c.raw, live.raw)};
    } else if constexpr (std::is_same_v<V, hn::Vec512<double>>) {
        return V{_mm512_mask3_fmadd_pd(a.raw, b.raw, c.raw, live.raw)};
    }
#endif
    if constexpr (!kMaskedNative<V>) return hn::IfThenElse(live, hn::MulAdd(a, b, c), c);
}

}  // namespace qjulia::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // include guard
