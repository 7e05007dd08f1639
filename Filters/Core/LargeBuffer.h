// Large scratch and result buffers of the numerical core.
//
// Filling freshly allocated memory costs a page fault per 4 KiB page; on Linux with
// transparent huge pages in "madvise" mode (a common default) a buffer can ask for 2 MiB pages
// instead, which makes the first touch of a large factor much cheaper (most of all on virtual
// machines, where page faults are expensive).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace mdcore
{
/// Asks for transparent huge pages on the 2 MiB-aligned part of [p, p + bytes). Only useful
/// before the memory is first touched; harmless (a no-op) where unsupported.
inline void advise_huge_pages(const void* p, std::size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t huge = std::uintptr_t(1) << 21;
  if (bytes < 2 * huge)
  {
    return;
  }
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(p) + huge - 1) & ~(huge - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(huge - 1);
  if (end > begin)
  {
    madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  }
#else
  (void)p;
  (void)bytes;
#endif
}

/// Returns the allocator's free memory to the system (glibc: malloc_trim; elsewhere nothing).
/// Memory freed on another thread stays in that thread's malloc arena, where this thread's
/// allocations cannot reuse it; a phase that frees much of it can hand it back before the next.
inline void release_free_memory()
{
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

/// Blocks of at least this size are placed on whole 2 MiB pages (aligned and rounded up), so
/// that all of a 1-2 MiB block, not just its aligned middle, gets huge pages.
constexpr std::size_t LargeBlock = std::size_t(1) << 20;

/// Allocates bytes (uninitialized) for a large buffer; free with release_large().
inline void* allocate_large(std::size_t bytes)
{
  void* p = nullptr;
#if defined(__linux__)
  constexpr std::size_t huge = std::size_t(1) << 21;
  if (bytes >= LargeBlock)
  {
    const std::size_t rounded = (bytes + huge - 1) / huge * huge;
    if (posix_memalign(&p, huge, rounded) != 0)
    {
      throw std::bad_alloc();
    }
#if defined(MADV_HUGEPAGE)
    madvise(p, rounded, MADV_HUGEPAGE);
#endif
    return p;
  }
#endif
  p = std::malloc(bytes > 0 ? bytes : 1);
  if (!p)
  {
    throw std::bad_alloc();
  }
  return p;
}

inline void release_large(void* p) noexcept
{
  std::free(p);
}

/// std::allocator with allocate_large.
template<typename T>
struct LargeAllocator
{
  using value_type = T;
  LargeAllocator() = default;
  template<typename U>
  LargeAllocator(const LargeAllocator<U>&) noexcept
  {
  }
  T* allocate(std::size_t n)
  {
    if (n > static_cast<std::size_t>(-1) / sizeof(T))
    {
      throw std::bad_alloc();
    }
    return static_cast<T*>(allocate_large(n * sizeof(T)));
  }
  void deallocate(T* p, std::size_t) noexcept { release_large(p); }
  template<typename U>
  bool operator==(const LargeAllocator<U>&) const noexcept
  {
    return true;
  }
  template<typename U>
  bool operator!=(const LargeAllocator<U>&) const noexcept
  {
    return false;
  }
};

/// An uninitialized large array of T (trivial types only).
template<typename T>
struct LargeArray
{
  struct Release
  {
    void operator()(T* p) const noexcept { release_large(p); }
  };
  std::unique_ptr<T[], Release> data;
  void reset(std::size_t n) { this->data.reset(n ? static_cast<T*>(allocate_large(n * sizeof(T))) : nullptr); }
  void reset() { this->data.reset(); }
  T* get() const { return this->data.get(); }
};

template<typename T>
using LargeVector = std::vector<T, LargeAllocator<T>>;
} // namespace mdcore
