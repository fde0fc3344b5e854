#pragma once
// A vector for scratch arrays that are written whole right after they are sized: its
// resize() leaves new integers and doubles uninitialized instead of clearing them first
// (the clearing was ~1% of a two-thread DEM step, in the list builds).
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace shaker {

template <class T, class Base = std::allocator<T>>
struct default_init_allocator : Base {
  using traits = std::allocator_traits<Base>;
  template <class U>
  struct rebind {
    using other = default_init_allocator<U, typename traits::template rebind_alloc<U>>;
  };
  using Base::Base;

  // Value-less construction default-initializes: nothing is written for trivial types.
  template <class U>
  void construct(U* where) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(where)) U;
  }
  template <class U, class... Args>
  void construct(U* where, Args&&... args) {
    traits::construct(static_cast<Base&>(*this), where, std::forward<Args>(args)...);
  }
};

template <class T>
using scratch_vector = std::vector<T, default_init_allocator<T>>;

}  // namespace shaker
