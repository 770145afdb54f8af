#include "deterministic_arena.h"

#include <sys/mman.h>

#include <cstdint>

namespace symcorr::detail {
namespace {

struct Arena {
  char* base = nullptr;
  std::size_t size = 0;
  std::size_t used = 0;
};

thread_local Arena* t_arena = nullptr;

bool in_arena(const Arena* a, const void* p) {
  return a && p >= a->base && p < a->base + a->size;
}

}  // namespace

ArenaScope::ArenaScope(std::size_t bytes) {
  void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
  t_arena = new Arena{static_cast<char*>(p), bytes, 0};
}

ArenaScope::~ArenaScope() {
  munmap(t_arena->base, t_arena->size);
  delete t_arena;
  t_arena = nullptr;
}

std::size_t ArenaScope::used() const { return t_arena ? t_arena->used : 0; }

void* arena_allocate(std::size_t bytes, std::size_t align) {
  Arena* a = t_arena;
  if (!a) return ::operator new(bytes);
  if (align < alignof(std::max_align_t)) align = alignof(std::max_align_t);
  std::size_t offset = (a->used + align - 1) & ~(align - 1);
  if (offset + bytes > a->size) throw std::bad_alloc();
  a->used = offset + bytes;
  return a->base + offset;
}

void arena_deallocate(void* p) noexcept {
  if (!p || in_arena(t_arena, p)) return;
  ::operator delete(p);
}

}  // namespace symcorr::detail
