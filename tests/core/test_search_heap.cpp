// The planners' queues and the huge-page allocator are internal: tested here through their
// headers in core/src.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "huge_pages.hpp"
#include "search_heap.hpp"

using brachiate::detail::HugePageAllocator;
using brachiate::detail::RadixHeap;
using brachiate::detail::SearchHeap;

namespace {

// Pushes and pops as Dijkstra does (every new key at least the last popped), checking each pop
// against a multiset of (key, slot): the key must be the least, and the pair one that was pushed.
template <class Heap>
void check_monotone_sequence(std::mt19937_64& rng, int kind) {
  std::uniform_real_distribution<double> u(0, 1);
  Heap heap;
  std::multiset<std::pair<double, std::uint32_t>> ref;
  double last = 0.0;
  std::uint32_t next_slot = 0;
  auto key_after = [&](double base) {
    switch (kind) {
      case 0: return base + u(rng);                                   // ordinary distances
      case 1: return base + std::floor(4 * u(rng)) * 0.25;           // many equal keys
      case 2: return base + 1e-300 * std::floor(8 * u(rng));         // tiny steps, denormals
      case 3: return base * (1 + 1e-15 * std::floor(3 * u(rng)));    // keys an ulp or two apart
      default: return base + std::ldexp(u(rng), static_cast<int>(64 * u(rng)) - 32);  // all scales
    }
  };
  for (int step = 0; step < 4000; ++step) {
    const bool push = ref.empty() || u(rng) < 0.55;
    if (push) {
      const double k = key_after(last);
      heap.push(k, next_slot);
      ref.emplace(k, next_slot++);
    } else {
      const auto item = heap.pop();
      REQUIRE(item.key == ref.begin()->first);
      const auto it = ref.find({item.key, item.slot});
      REQUIRE(it != ref.end());
      ref.erase(it);
      REQUIRE(item.key >= last);
      last = item.key;
    }
    REQUIRE(heap.empty() == ref.empty());
  }
  while (!ref.empty()) {
    const auto item = heap.pop();
    REQUIRE(item.key == ref.begin()->first);
    ref.erase(ref.find({item.key, item.slot}));
  }
  REQUIRE(heap.empty());
}

}  // namespace

TEST_CASE("the radix heap pops every key in order, as a sorted multiset does", "[planner][heap]") {
  std::mt19937_64 rng(13);
  for (int kind = 0; kind < 5; ++kind)
    for (int round = 0; round < 20; ++round) check_monotone_sequence<RadixHeap>(rng, kind);
}

TEST_CASE("the 4-ary heap pops every key in order, as a sorted multiset does", "[planner][heap]") {
  std::mt19937_64 rng(14);
  for (int kind = 0; kind < 5; ++kind)
    for (int round = 0; round < 20; ++round) check_monotone_sequence<SearchHeap>(rng, kind);
}

TEST_CASE("the radix heap starts again from zero after clear", "[planner][heap]") {
  RadixHeap heap;
  heap.push(5.0, 1);
  heap.push(7.0, 2);
  REQUIRE(heap.pop().key == 5.0);
  heap.clear();
  REQUIRE(heap.empty());
  heap.push(0.5, 3);  // below the last key popped before the clear
  heap.push(0.0, 4);
  REQUIRE(heap.pop().slot == 4);
  REQUIRE(heap.pop().slot == 3);
  REQUIRE(heap.empty());
}

TEST_CASE("vectors on the huge-page allocator hold their values, small and large", "[planner][heap]") {
  for (std::size_t n : {std::size_t{10}, std::size_t{3} << 20}) {  // 80 bytes and 24 MiB
    std::vector<double, HugePageAllocator<double>> v(n, 1.5);
    for (std::size_t i = 0; i < n; i += 4099) v[i] = static_cast<double>(i);
    v.push_back(-2.0);
    REQUIRE(v.size() == n + 1);
    REQUIRE(v[0] == 0.0);
    REQUIRE(v[n - 1] == ((n - 1) % 4099 == 0 ? static_cast<double>(n - 1) : 1.5));
    REQUIRE(v.back() == -2.0);
    auto w = v;  // copies through the allocator too
    REQUIRE(w == v);
  }
}
