// Scene::index_of / Scene::handhold keep id -> index tables between calls (core/src/scene.cpp).
// The scene is a plain value with a public vector, so the tables must stay right through any edit
// made to it directly: random edit sequences, checked after every edit against a linear search.
#include <brachiate/brachiate.hpp>

#include <catch2/catch.hpp>
#include <algorithm>
#include <random>
#include <string>
#include <thread>
#include <vector>

using namespace brachiate;

namespace {

std::ptrdiff_t reference(const Scene& s, HandholdId id) {
  for (std::size_t i = 0; i < s.handholds.size(); ++i)
    if (s.handholds[i].id == id) return static_cast<std::ptrdiff_t>(i);
  return -1;
}

Scene forest(std::size_t n, HandholdId first_id) {
  Scene s;
  for (std::size_t i = 0; i < n; ++i)
    s.handholds.push_back(Handhold{first_id + static_cast<HandholdId>(i), {static_cast<double>(i), 0, 0}});
  s.start = s.handholds.front().id;
  s.goal = s.handholds.back().id;
  return s;
}

// Every id in use and a few that are not, looked up twice (the second look uses a built table).
void check_all(const Scene& s, HandholdId max_id) {
  for (int pass = 0; pass < 2; ++pass) {
    for (const Handhold& h : s.handholds) {
      REQUIRE(s.index_of(h.id) == reference(s, h.id));
      REQUIRE(&s.handhold(h.id) == &s.handholds[static_cast<std::size_t>(reference(s, h.id))]);
    }
    for (HandholdId id : {HandholdId{-1}, max_id + 1, max_id + 5000, HandholdId{1} << 40})
      REQUIRE(s.index_of(id) == reference(s, id));
  }
}

}  // namespace

TEST_CASE("handhold lookups stay right through random edits, reorders and copies", "[scene]") {
  std::mt19937_64 rng(12);
  for (HandholdId first_id : {HandholdId{0}, HandholdId{1} << 33}) {  // the dense table and the hash map
    Scene a = forest(300, first_id);
    HandholdId next_id = first_id + 300;
    Scene b = a, c = a;  // copies share nothing: edits to one never show in the others
    for (int step = 0; step < 400; ++step) {
      Scene& s = step % 3 == 0 ? a : step % 3 == 1 ? b : c;  // three vectors: more than the two tables
      const std::size_t n = s.handholds.size();
      auto pick = [&] { return static_cast<std::size_t>(rng() % n); };
      // A few lookups before the edit so that a table exists for this vector.
      for (int k = 0; k < 3; ++k) {
        const HandholdId id = s.handholds[pick()].id;
        REQUIRE(s.index_of(id) == reference(s, id));
      }
      switch (rng() % 8) {
        case 0: s.handholds.push_back(Handhold{next_id++, {0, 1, 0}}); break;                     // add
        case 1: s.handholds.erase(s.handholds.begin() + static_cast<std::ptrdiff_t>(pick())); break;  // remove
        case 2: s.handholds[pick()].position += Vec3{0.1, 0, 0}; break;                            // move
        case 3: std::swap(s.handholds[pick()], s.handholds[pick()]); break;                        // reorder
        case 4: std::shuffle(s.handholds.begin(), s.handholds.end(), rng); break;
        case 5: s.handholds[pick()].id = next_id++; break;  // an id renamed: the old one is gone
        case 6: s = (&s == &a ? b : a); break;              // assigned from another scene
        case 7: {                                            // removed and added back at the end
          const std::size_t i = pick();
          const Handhold h = s.handholds[i];
          s.handholds.erase(s.handholds.begin() + static_cast<std::ptrdiff_t>(i));
          s.handholds.push_back(h);
          break;
        }
      }
      if (s.handholds.size() < 100) s.handholds.push_back(Handhold{next_id++, {0, 2, 0}});
      check_all(s, next_id);
      const Scene copy = s;  // a fresh copy answers the same
      check_all(copy, next_id);
    }
  }
}

TEST_CASE("handhold of an unknown id throws the same message with the tables", "[scene]") {
  Scene s = forest(500, 0);
  REQUIRE(s.handhold(250).id == 250);
  REQUIRE(s.handhold(250).id == 250);
  s.handholds.erase(s.handholds.begin() + 250);
  REQUIRE(s.index_of(250) == -1);
  REQUIRE(s.index_of(251) == 250);
  try {
    (void)s.handhold(250);
    FAIL("no exception");
  } catch (const InvalidArgument& e) {
    REQUIRE(std::string(e.what()) == "no handhold has id 250");
  }
}

TEST_CASE("handhold lookups from several threads at once", "[scene]") {
  const Scene s = forest(2000, 7);
  std::vector<std::thread> pool;
  std::vector<int> wrong(4, 0);
  for (int t = 0; t < 4; ++t)
    pool.emplace_back([&, t] {
      for (int r = 0; r < 3; ++r)
        for (const Handhold& h : s.handholds) wrong[static_cast<std::size_t>(t)] += s.index_of(h.id) != reference(s, h.id);
    });
  for (std::thread& th : pool) th.join();
  REQUIRE(wrong == std::vector<int>(4, 0));
}
