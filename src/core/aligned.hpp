#pragma once
// std::vector storage aligned for SIMD and FFTW (64 bytes). Blocks of 4 MiB
// and more are aligned to 2 MiB and offered to the kernel as transparent huge
// pages: a gigabyte-sized grid then costs hundreds, not hundreds of
// thousands, of page faults on first touch.
#include <sys/mman.h>

#include <cstddef>
#include <new>
#include <utility>
#include <vector>

namespace greenpack {

template <class T, std::size_t Align = 64>
struct AlignedAllocator {
  using value_type = T;
  static constexpr std::size_t huge = std::size_t(2) << 20;
  AlignedAllocator() = default;
  template <class U>
  AlignedAllocator(const AlignedAllocator<U, Align>&) {}
  template <class U>
  struct rebind { using other = AlignedAllocator<U, Align>; };
  static std::size_t alignment(std::size_t bytes) { return bytes >= 2 * huge ? huge : Align; }
  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    void* p = ::operator new(bytes, std::align_val_t(alignment(bytes)));
    if (bytes >= 2 * huge) madvise(p, bytes / huge * huge, MADV_HUGEPAGE);  // a hint; failure is harmless
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) { ::operator delete(p, std::align_val_t(alignment(n * sizeof(T)))); }
  // resize() leaves new elements default-initialised (for doubles: not
  // zeroed), so a large grid can be first touched in parallel by its users
  template <class U>
  void construct(U* p) noexcept { ::new (static_cast<void*>(p)) U; }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) { ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...); }
  bool operator==(const AlignedAllocator&) const { return true; }
};

template <class T>
using AlignedVector = std::vector<T, AlignedAllocator<T>>;

}  // namespace greenpack
