#pragma once
/// @file keep_storage.hpp
/// Internal: resizing vectors of vectors without giving their inner storage back, for the
/// stages' output-reusing forms (docs/performance.md, "Allocations").

#include <bit>
#include <cstddef>
#include <utility>
#include <vector>

namespace asvp::detail {

/// Resizes `v` to `n`. Elements beyond `n` are moved onto `spare` instead of being destroyed,
/// and a growing `v` takes them back from there before it default-constructs new ones. The
/// last element parked is the first taken back, so position k of `v` always gets the same
/// element object back, with whatever capacity it has grown to: the storage per position only
/// grows, and a steady state stops allocating once every position has held its largest
/// contents (and `spare` keeps room for all of them). The contents of the elements taken back
/// are stale: the caller overwrites them.
template <class T>
void resize_keeping(std::vector<T>& v, std::size_t n, std::vector<T>& spare) {
  while (v.size() > n) {
    spare.push_back(std::move(v.back()));
    v.pop_back();
  }
  while (v.size() < n) {
    if (spare.empty()) {
      v.emplace_back();
    } else {
      v.push_back(std::move(spare.back()));
      spare.pop_back();
    }
  }
  // Room to park every element: a later shrink must not allocate either (without it, the
  // spare list would grow whenever a cycle is smaller relative to the largest seen so far).
  const std::size_t total = v.size() + spare.size();
  if (spare.capacity() < total) spare.reserve(total);
}

/// Makes room for `n` elements, growing the capacity to the next power of two: storage sized
/// by the traffic (agents, voxels per layer) then grows in a few steps, not at every new
/// maximum.
template <class T>
void reserve_rounded(std::vector<T>& v, std::size_t n) {
  if (v.capacity() < n) v.reserve(std::bit_ceil(n));
}

}  // namespace asvp::detail
