// Every header the kernel templates (packet_kernel.h, eye_kernel.h,
// camera_kernel.h, kernel_dispatch.h) use from outside themselves.
//
// render_kernels_avx512.cpp includes this file before it switches the
// compiler's target to AVX-512, then the kernel headers: the target applies
// to the functions defined after the switch, so only the kernels' own code is
// compiled for AVX-512, and what they use from std, Eigen, TBB, Embree and the
// rest of beeview keeps the code of its definitions (compiled for any CPU). A
// kernel header that needs a header from outside the kernel headers has it
// added here, not to itself.
#pragma once

#if defined(__x86_64__)
#include <immintrin.h>
#endif
#include <pmmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <xmmintrin.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include <embree3/rtcore.h>

#include "beeview/core/angles.h"
#include "beeview/render/renderer.h"
#include "cone_offsets.h"
#include "kernels.h"
#include "scene_kernels.h"
#include "sky_packet.h"
