// Internal: an open-addressing hash map from 64-bit keys to ints (no erase), much lighter than
// std::unordered_map on the millions of lookups that the refinement's node identification and
// frontier sets make.
#pragma once
#include <algorithm>
#include <cstdint>
#include <cstddef>
#include <utility>
#include <vector>

namespace gearquad::detail {

using Key = std::uint64_t;

class Key_map {
public:
  explicit Key_map(std::size_t expected = 16) { rehash(std::max<std::size_t>(16, expected * 10 / 7 + 1)); }
  int* find(Key k) {
    const std::size_t i = locate(k);
    return i == npos ? nullptr : &slots_[i].value;
  }
  const int* find(Key k) const {
    const std::size_t i = locate(k);
    return i == npos ? nullptr : &slots_[i].value;
  }
  bool contains(Key k) const { return find(k) != nullptr; }
  /// Inserts (k, v) unless k is present; returns the stored value and whether it was inserted.
  std::pair<int*, bool> insert(Key k, int v) {
    if (10 * (size_ + 1) > 7 * slots_.size()) rehash(slots_.size() * 2); // linear probing stays short at 0.7
    for (std::size_t i = slot(k);; i = (i + 1) & mask_) {
      if (slots_[i].key == k) return {&slots_[i].value, false};
      if (slots_[i].key == empty) { slots_[i] = {k, v}; ++size_; return {&slots_[i].value, true}; }
    }
  }
  /// Starts loading the slot of k into the cache (the table is far larger than the cache, so
  /// several lookups issued together overlap their misses).
  void prefetch(Key k) const { __builtin_prefetch(&slots_[slot(k)]); }
  std::size_t size() const { return size_; }
  void clear() { std::fill(slots_.begin(), slots_.end(), Slot{}); size_ = 0; }

private:
  static constexpr Key empty = ~Key(0);
  struct Slot { Key key = empty; int value = 0; }; // key and value in one cache line: one miss
  std::vector<Slot> slots_;
  std::size_t mask_ = 0, size_ = 0;
  static constexpr std::size_t npos = ~std::size_t(0);
  std::size_t locate(Key k) const { // the slot holding k, or npos
    for (std::size_t i = slot(k);; i = (i + 1) & mask_) {
      if (slots_[i].key == empty) return npos;
      if (slots_[i].key == k) return i;
    }
  }
  std::size_t slot(Key k) const {
    k += 0x9e3779b97f4a7c15ull; // splitmix64 finalizer spreads the structured keys
    k = (k ^ (k >> 30)) * 0xbf58476d1ce4e5b9ull;
    k = (k ^ (k >> 27)) * 0x94d049bb133111ebull;
    return static_cast<std::size_t>(k ^ (k >> 31)) & mask_;
  }
  void rehash(std::size_t cap) {
    std::size_t c = 16;
    while (c < cap) c <<= 1;
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(c, Slot{});
    mask_ = c - 1;
    size_ = 0;
    for (const Slot& e : old) if (e.key != empty) insert(e.key, e.value);
  }
};

} // namespace gearquad::detail
