// The render kernels for any CPU (kernels.h): compiled for the build's
// baseline target, like the rest of the library.
#include "kernel_deps.h"
#include "kernel_dispatch.h"

namespace beeview::render::kernels {
template struct Kernels<GenericIsa>;
}  // namespace beeview::render::kernels
