#pragma once
// The priority queue of the planners' searches: a 4-ary min-heap of (key, slot) with lazy
// deletion (a slot may be in it more than once; the search skips the settled ones). Four
// children a level halve the depth of a binary heap and keep a node's children in one cache line.
#include <cstdint>
#include <vector>

namespace brachiate::detail {

class SearchHeap {
 public:
  struct Item {
    double key;
    std::uint32_t slot;
  };
  bool empty() const { return a_.empty(); }
  void clear() { a_.clear(); }
  const Item& top() const { return a_.front(); }
  void push(double key, std::uint32_t slot) {
    std::size_t i = a_.size();
    a_.push_back({key, slot});
    while (i > 0) {
      const std::size_t p = (i - 1) / 4;
      if (!(key < a_[p].key)) break;
      a_[i] = a_[p];
      i = p;
    }
    a_[i] = {key, slot};
  }
  Item pop() {
    const Item top = a_.front();
    const Item last = a_.back();
    a_.pop_back();
    const std::size_t n = a_.size();
    if (n == 0) return top;
    std::size_t i = 0;
    for (;;) {
      const std::size_t c = 4 * i + 1;
      if (c >= n) break;
      std::size_t best = c;
      const std::size_t end = c + 4 < n ? c + 4 : n;
      for (std::size_t j = c + 1; j < end; ++j)
        if (a_[j].key < a_[best].key) best = j;
      if (!(a_[best].key < last.key)) break;
      a_[i] = a_[best];
      i = best;
    }
    a_[i] = last;
    return top;
  }

 private:
  std::vector<Item> a_;
};

}  // namespace brachiate::detail
