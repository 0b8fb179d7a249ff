#pragma once
// OpenList: A*'s priority queue over node indices.
//
// A 4-ary min-heap of 16-byte entries (four children fill one cache line) that knows where
// each node sits, so an improved node moves up in place instead of being pushed again, and
// the heap holds each open node once. It is fronted by a stack for entries whose f equals
// the f of the entry taken from the heap last: nothing in the heap can come before them,
// and on open ground most new nodes are such, so they skip the heap altogether.
// Order: lowest f first; among equal f in the heap, the largest g (the deepest node) first.
// With a consistent heuristic a node on the stack is never improved; with an inconsistent
// one it is pushed again and its first entry to come out stands for it (A* closes it then).
#include <cstdint>
#include <vector>

#include "engine/core/lazy_zero_array.hpp"

namespace drift {

class OpenList {
 public:
  struct Entry {
    std::int64_t f;     // f quantised by the caller, so equal costs compare equal exactly
    float g;            // only breaks ties, so single precision is enough
    std::uint32_t node;
  };

  // Sizes the position table for node indices below `nodes` and empties the list. A node's
  // position is written when it is pushed and read only while it is open, so the table is
  // never cleared, and it costs memory only where a search has been.
  void reset(std::size_t nodes) {
    if (pos_.size() != nodes) pos_ = LazyZeroArray<std::uint32_t>(nodes);
    heap_.clear();
    same_f_.clear();
    last_f_ = -1;
  }
  bool empty() const { return heap_.empty() && same_f_.empty(); }
  std::size_t bytes() const {
    return (heap_.capacity() + same_f_.capacity()) * sizeof(Entry) + pos_.size() * sizeof(std::uint32_t);
  }

  // A node entering the open list.
  void push(Entry e) {
    if (e.f == last_f_) {
      pos_[e.node] = kOnStack;
      same_f_.push_back(e);
      return;
    }
    heap_.push_back(e);
    sift_up(heap_.size() - 1, e);
  }

  // A node already on the open list, reached with a lower g.
  void improve(Entry e) {
    const std::uint32_t at = pos_[e.node];
    if (at == kOnStack || at == kNowhere) {
      push(e);
      return;
    }
    sift_up(at, e);
  }

  Entry pop() {
    if (!same_f_.empty()) {
      const Entry e = same_f_.back();
      same_f_.pop_back();
      return e;
    }
    const Entry top = heap_.front();
    pos_[top.node] = kNowhere;
    last_f_ = top.f;
    const Entry last = heap_.back();
    heap_.pop_back();
    if (!heap_.empty()) sift_down(last);
    return top;
  }

 private:
  static constexpr std::uint32_t kNowhere = 0xffffffffu;
  static constexpr std::uint32_t kOnStack = 0xfffffffeu;

  static bool before(const Entry& a, const Entry& b) { return a.f < b.f || (a.f == b.f && a.g > b.g); }

  void place(std::size_t i, const Entry& e) {
    heap_[i] = e;
    pos_[e.node] = static_cast<std::uint32_t>(i);
  }

  void sift_up(std::size_t i, Entry e) {
    while (i > 0) {
      const std::size_t parent = (i - 1) / 4;
      if (!before(e, heap_[parent])) break;
      place(i, heap_[parent]);
      i = parent;
    }
    place(i, e);
  }

  // Moves the hole at the root down along the smallest children until `last` fits there.
  void sift_down(Entry last) {
    const std::size_t n = heap_.size();
    std::size_t i = 0;
    while (true) {
      const std::size_t first = 4 * i + 1;
      if (first >= n) break;
      std::size_t best = first;
      if (first + 4 <= n) {
        const std::size_t a = before(heap_[first + 1], heap_[first]) ? first + 1 : first;
        const std::size_t b = before(heap_[first + 3], heap_[first + 2]) ? first + 3 : first + 2;
        best = before(heap_[b], heap_[a]) ? b : a;
      } else {
        for (std::size_t c = first + 1; c < n; ++c) {
          if (before(heap_[c], heap_[best])) best = c;
        }
      }
      if (!before(heap_[best], last)) break;
      place(i, heap_[best]);
      i = best;
    }
    place(i, last);
  }

  std::vector<Entry> heap_;
  std::vector<Entry> same_f_;
  LazyZeroArray<std::uint32_t> pos_;  // per open node: heap index, kOnStack or kNowhere
  std::int64_t last_f_ = -1;        // f of the last entry taken from the heap
};

}  // namespace drift
