// The render kernels for AVX-512 CPUs (x86-64-v4; kernels.h): the 16-lane
// loops become single instructions. Only the kernels' own functions are
// compiled for AVX-512: everything they include comes first (kernel_deps.h),
// compiled for any CPU, and then the target is switched on for the kernel
// headers. GCC takes the target for a region of the file; clang takes it as
// an attribute on every function declared in the region (lambdas included),
// which has the same effect.
#include "kernel_deps.h"

#if BEEVIEW_HAVE_AVX512_KERNELS
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx512f,avx512vl,avx512bw,avx512dq,avx512cd,avx2,fma,bmi,bmi2,lzcnt,popcnt,f16c,movbe"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("arch=x86-64-v4")
// GCC 12's AVX-512 headers trip -Wuninitialized on _mm512_undefined_* (a known
// false positive); -Wpsabi notes that functions pass __m512 by value (internal, inlined).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

#include "packet_kernel_avx512.h"
#include "kernel_dispatch.h"

namespace beeview::render::kernels {
template struct Kernels<Avx512Isa>;
}  // namespace beeview::render::kernels

#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC diagnostic pop
#pragma GCC pop_options
#endif
#endif
