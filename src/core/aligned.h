#pragma once
// An allocator whose blocks start on a cache-line boundary (64 bytes).
//
// Why: glibc's malloc returns large blocks 16 bytes past a page boundary, so an array of
// 64- or 128-byte records (the DEM's per-particle working records) would straddle one more
// cache line per record than it needs: every partner read in the contact loop would touch
// three lines instead of two (issue 3). std::vector<T, CacheAligned<T>> keeps the records
// aligned.
#include <cstddef>
#include <new>
#include <vector>

namespace tsunagi {

inline constexpr std::size_t kCacheLine = 64;

template <class T> struct CacheAligned {
  using value_type = T;
  CacheAligned() = default;
  template <class U> CacheAligned(const CacheAligned<U> &) {}
  T *allocate(std::size_t n) {
    return static_cast<T *>(::operator new(n * sizeof(T), std::align_val_t(kCacheLine)));
  }
  void deallocate(T *p, std::size_t) { ::operator delete(p, std::align_val_t(kCacheLine)); }
  template <class U> bool operator==(const CacheAligned<U> &) const { return true; }
  template <class U> bool operator!=(const CacheAligned<U> &) const { return false; }
};

template <class T> using CacheAlignedVector = std::vector<T, CacheAligned<T>>;

} // namespace tsunagi
