#pragma once
// Private: a monotonic memory arena that makes CGAL's skeletonization deterministic.
//
// CGAL::Mean_curvature_flow_skeletonization orders edges to collapse in a
// std::set keyed by Polyhedron handles, i.e. by memory address. With the
// default allocator the order depends on the heap's history, so the same mesh
// skeletonized twice in one process gives different skeletons. Inside an
// `ArenaScope` every allocation made through `ArenaAllocator` comes from one
// reserved region with a bump pointer: addresses increase with allocation
// order, so address comparisons become a pure function of the input.
// (Defining CGAL_ALLOCATOR to ArenaAllocator before including CGAL routes the
// Polyhedron's and triangulation's items there.)
#include <cstddef>
#include <new>

namespace symcorr::detail {

/// Reserves `bytes` of address space (pages are committed lazily) and makes it
/// the current thread's arena until destruction. Not nestable.
class ArenaScope {
 public:
  explicit ArenaScope(std::size_t bytes = std::size_t(16) << 30);
  ~ArenaScope();
  ArenaScope(const ArenaScope&) = delete;
  ArenaScope& operator=(const ArenaScope&) = delete;
  /// Bytes handed out so far.
  std::size_t used() const;
};

/// Allocate from the current thread's arena, or from ::operator new when none is active.
void* arena_allocate(std::size_t bytes, std::size_t align);
/// Release: a no-op for arena memory, ::operator delete otherwise.
void arena_deallocate(void* p) noexcept;

template <class T>
struct ArenaAllocator {
  using value_type = T;
  template <class U>
  struct rebind {
    using other = ArenaAllocator<U>;
  };
  ArenaAllocator() noexcept = default;
  template <class U>
  ArenaAllocator(const ArenaAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(arena_allocate(n * sizeof(T), alignof(T))); }
  void deallocate(T* p, std::size_t) noexcept { arena_deallocate(p); }
  template <class U>
  bool operator==(const ArenaAllocator<U>&) const noexcept { return true; }
  template <class U>
  bool operator!=(const ArenaAllocator<U>&) const noexcept { return false; }
};

}  // namespace symcorr::detail
