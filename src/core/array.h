#pragma once
// Array<T>: the storage of every per-point and per-pixel attribute.
//
// A std::vector whose resize() leaves new trivially-constructible elements uninitialised. Readers
// resize once and then fill the elements from several threads; a value-initialising resize would
// first-touch every fresh page serially (about 2-15 us per 4 KiB page on our VMs), which costs more
// than parsing a binary file. Callers must write every element they resize into.

#include <sys/mman.h>

#include <cstdint>
#include <memory>
#include <new>
#include <type_traits>
#include <vector>

namespace pcan::core {

template <typename T>
struct DefaultInitAllocator : std::allocator<T> {
  template <typename U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  DefaultInitAllocator() = default;
  template <typename U>
  DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}

  // Arrays of 2 MiB and more get their own 2 MiB-aligned mapping with MADV_HUGEPAGE: the first
  // touch then costs one fault per 2 MiB instead of one per 4 KiB.
  static constexpr std::size_t kHuge = std::size_t{2} << 20;
  static std::size_t mappedBytes(std::size_t n) { return (n * sizeof(T) + kHuge - 1) / kHuge * kHuge; }
  T* allocate(std::size_t n) {
    if (n * sizeof(T) < kHuge) return std::allocator<T>::allocate(n);
    const std::size_t len = mappedBytes(n);
    void* raw = ::mmap(nullptr, len + kHuge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) throw std::bad_alloc();
    const auto r = reinterpret_cast<std::uintptr_t>(raw);
    const std::uintptr_t a = (r + kHuge - 1) / kHuge * kHuge;
    if (a > r) ::munmap(raw, a - r);
    if (r + kHuge > a) ::munmap(reinterpret_cast<void*>(a + len), r + kHuge - a);
    ::madvise(reinterpret_cast<void*>(a), len, MADV_HUGEPAGE);
    return reinterpret_cast<T*>(a);
  }
  void deallocate(T* p, std::size_t n) {
    if (n * sizeof(T) < kHuge) return std::allocator<T>::deallocate(p, n);
    ::munmap(p, mappedBytes(n));
  }

  template <typename U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;  // default-init: no zeroing for trivial types
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

template <typename T>
using Array = std::vector<T, DefaultInitAllocator<T>>;

// Gives the whole pages inside [data, data + bytes) back to the system: the memory reads as zeros
// afterwards. For a large array whose front is done with while its back is still in use (a cloud
// uploaded to the GPU a chunk at a time).
inline void releasePages(void* data, std::size_t bytes) {
  constexpr std::uintptr_t kPage = 4096;
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kPage - 1) / kPage * kPage;
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) / kPage * kPage;
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_DONTNEED);
}

}  // namespace pcan::core
