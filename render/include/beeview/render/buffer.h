// Storage for the renderer's large read-mostly tables (texel tiles, per-triangle
// uv): 64-byte aligned, so that a 4 x 4 texel tile is exactly one cache line;
// buffers of 4 MiB and more are also 2 MiB aligned and advised for transparent
// huge pages (Linux madvise; ignored where THP is off), so that the scattered
// reads of a view do not miss the TLB (bench render, disk 441: see docs/renderer.md).
// Such a buffer is rounded up to whole 2 MiB pages (at most 2 MiB more each).
#pragma once

#include <cstddef>
#include <vector>

namespace beeview::render {

namespace detail {
// Raw storage as described above; bytes > 0. Throws std::bad_alloc.
void* allocate_buffer(std::size_t bytes);
// Frees storage from allocate_buffer(bytes), with the same bytes.
void free_buffer(void* p, std::size_t bytes) noexcept;

template <class T>
struct BufferAllocator {
  using value_type = T;
  BufferAllocator() = default;
  template <class U>
  BufferAllocator(const BufferAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(allocate_buffer(n * sizeof(T))); }
  void deallocate(T* p, std::size_t n) noexcept { free_buffer(p, n * sizeof(T)); }
  template <class U>
  bool operator==(const BufferAllocator<U>&) const noexcept { return true; }
  template <class U>
  bool operator!=(const BufferAllocator<U>&) const noexcept { return false; }
};
}  // namespace detail

// A vector on BufferAllocator storage.
template <class T>
using Buffer = std::vector<T, detail::BufferAllocator<T>>;

}  // namespace beeview::render
