// Sensei's replacement of the global operator new (C++ [replacement.functions]), linked into the
// `sensei` program, the test programs and the benchmarks: a block of 2 MiB or more is marked for
// transparent huge pages (madvise MADV_HUGEPAGE) before anything touches it.
//
// Why: a command's voxel grids, distance transforms, clearances and displaced-voxel sets are
// arrays of megabytes, written once and then read at scattered cells. With 4 KiB pages the
// first touch of every page is a page fault, and the scattered reads miss the TLB; on the 2-core
// VM this project is measured on, page faults were a quarter of the CPU of setting up a cube6
// plan. Linux's default THP mode (`madvise` in /sys/kernel/mm/transparent_hugepage/enabled)
// gives huge pages only to memory advised so; glibc's own switch for this (the
// glibc.malloc.hugetlb=1 tunable) is an environment variable, read before main. Where THP is
// off (`never`) the advice does nothing; results never depend on it, only the time.
#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>
#include <new>

namespace {

constexpr std::uintptr_t kHugePageBytes = std::uintptr_t{2} << 20;
constexpr std::uintptr_t kPageBytes = 4096;

void* allocate(std::size_t size) {
  void* block = std::malloc(size == 0 ? 1 : size);
  if (block == nullptr) throw std::bad_alloc();
  if (size >= kHugePageBytes) {
    // madvise wants a page-aligned start; the pages around the block are the allocator's.
    const std::uintptr_t begin = reinterpret_cast<std::uintptr_t>(block) & ~(kPageBytes - 1);
    const std::uintptr_t end = reinterpret_cast<std::uintptr_t>(block) + size;
    madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // advice: may fail
  }
  return block;
}

}  // namespace

void* operator new(std::size_t size) {
  return allocate(size);
}

void* operator new[](std::size_t size) {
  return allocate(size);
}

void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return allocate(size);
  } catch (...) {
    return nullptr;
  }
}

void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return allocate(size);
  } catch (...) {
    return nullptr;
  }
}

void operator delete(void* block) noexcept {
  std::free(block);
}

void operator delete[](void* block) noexcept {
  std::free(block);
}

void operator delete(void* block, std::size_t) noexcept {
  std::free(block);
}

void operator delete[](void* block, std::size_t) noexcept {
  std::free(block);
}

void operator delete(void* block, const std::nothrow_t&) noexcept {
  std::free(block);
}

void operator delete[](void* block, const std::nothrow_t&) noexcept {
  std::free(block);
}
