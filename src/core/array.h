#pragma once
// Array<T>: the storage of every per-point and per-pixel attribute.
//
// A std::vector whose resize() leaves new trivially-constructible elements uninitialised. Readers
// resize once and then fill the elements from several threads; a value-initialising resize would
// first-touch every fresh page serially (about 2-15 us per 4 KiB page on our VMs), which costs more
// than parsing a binary file. Callers must write every element they resize into.

#include <memory>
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

}  // namespace pcan::core
