#include "beeview/render/buffer.h"

#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace beeview::render::detail {

namespace {
constexpr std::size_t kCacheLine = 64;
constexpr std::size_t kHugePage = std::size_t{2} << 20;
bool on_huge_pages(std::size_t bytes) { return bytes >= 2 * kHugePage; }
}  // namespace

void* allocate_buffer(std::size_t bytes) {
  if (!on_huge_pages(bytes)) return ::operator new(bytes, std::align_val_t(kCacheLine));
  const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void* p = ::operator new(rounded, std::align_val_t(kHugePage));
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  madvise(p, rounded, MADV_HUGEPAGE);  // advice: failure leaves ordinary pages
#endif
  return p;
}

void free_buffer(void* p, std::size_t bytes) noexcept {
  ::operator delete(p, on_huge_pages(bytes) ? std::align_val_t(kHugePage) : std::align_val_t(kCacheLine));
}

}  // namespace beeview::render::detail
