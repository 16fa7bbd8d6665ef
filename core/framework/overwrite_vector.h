#pragma once
// A std::vector whose resize() leaves new elements of a trivial type
// uninitialised, for buffers a pass writes whole right after it sizes them:
// the trunk pipeline zero-filled about 11 MB a run (indices, polar
// coordinates, heights) only to overwrite it, about 0.7 ms of 17. Anything
// else (push_back, assign, copies, value-initialising constructors) is
// std::vector's.
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace orchard {

template <class T>
class DefaultInitAllocator : public std::allocator<T> {
 public:
  template <class U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  using std::allocator<T>::allocator;
  // resize(n) constructs with no arguments: default-initialise (no zeroing).
  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

template <class T>
using OverwriteVector = std::vector<T, DefaultInitAllocator<T>>;

}  // namespace orchard
