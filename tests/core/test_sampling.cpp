#include <brachiate/brachiate.hpp>

#include <catch2/catch.hpp>
#include <cmath>
#include <set>
#include <tuple>

using namespace brachiate;

namespace {
std::tuple<int, int, int> cell_index(const SamplingParams& p, const CellGrid& g, const Vec3& x) {
  int idx[3];
  const int n[3] = {g.nx, g.ny, g.nz};
  for (int k = 0; k < 3; ++k)
    idx[k] = std::min(n[k] - 1, static_cast<int>(std::floor((x[k] - p.box.min[k]) / g.cell[k])));
  return {idx[0], idx[1], idx[2]};
}
}  // namespace

TEST_CASE("every non-empty cell holds one handhold, inside the cell", "[sampling]") {
  for (double empty : {0.0, 0.35}) {
    SamplingParams p;
    p.box = {{-3, 1, 2}, {9, 6, 7.5}};
    p.cell_size = 0.8;
    p.empty_probability = empty;
    p.seed = 42;
    const CellGrid g = cell_grid(p);
    const Scene s = sample_scene(p);
    std::set<std::tuple<int, int, int>> used;
    for (const Handhold& h : s.handholds) {
      const auto c = cell_index(p, g, h.position);
      CHECK(used.insert(c).second);  // no cell twice
      const int idx[3] = {std::get<0>(c), std::get<1>(c), std::get<2>(c)};
      for (int k = 0; k < 3; ++k) {
        CHECK(h.position[k] >= p.box.min[k] + idx[k] * g.cell[k] - 1e-9);
        CHECK(h.position[k] <= p.box.min[k] + (idx[k] + 1) * g.cell[k] + 1e-9);
      }
    }
    const std::size_t cells = static_cast<std::size_t>(g.nx) * g.ny * g.nz;
    if (empty == 0.0) {
      CHECK(s.handholds.size() == cells);
    } else {
      // Binomial: the empty share lies within 5 sigma of its expectation.
      const double kept = static_cast<double>(s.handholds.size()) / static_cast<double>(cells);
      const double sigma = std::sqrt(empty * (1 - empty) / static_cast<double>(cells));
      CHECK(std::abs((1 - kept) - empty) < 5 * sigma);
    }
  }
}

TEST_CASE("the cells tile the box exactly", "[sampling]") {
  SamplingParams p;
  p.box = {{0, 0, 0}, {10, 3, 2}};
  p.cell_size = 0.9;
  const CellGrid g = cell_grid(p);
  CHECK(g.nx == 11);
  CHECK(g.ny == 3);
  CHECK(g.nz == 2);
  CHECK(g.nx * g.cell.x == Approx(10.0).epsilon(1e-12));
  CHECK(g.nz * g.cell.z == Approx(2.0).epsilon(1e-12));
}

TEST_CASE("start and goal sit at opposing corners of the box", "[sampling]") {
  SamplingParams p;
  p.box = {{1, 2, 3}, {8, 5, 6}};
  p.empty_probability = 0.9;  // corner cells are never empty
  for (std::uint64_t seed = 1; seed < 20; ++seed) {
    p.seed = seed;
    const Scene s = sample_scene(p);
    CHECK(s.handhold(s.start).position == p.box.min);
    CHECK(s.handhold(s.goal).position == p.box.max);
    CHECK(s.start != s.goal);
    validate(s);
  }
}

TEST_CASE("the same seed gives the same scene, another seed another", "[sampling]") {
  SamplingParams p;
  p.empty_probability = 0.2;
  p.seed = 123;
  const Scene a = sample_scene(p);
  const Scene b = sample_scene(p);
  CHECK(a == b);
  p.seed = 124;
  const Scene c = sample_scene(p);
  CHECK_FALSE(a == c);
}

TEST_CASE("bad sampling parameters are refused by name", "[sampling]") {
  SamplingParams p;
  p.cell_size = -1;
  CHECK_THROWS_WITH(sample_scene(p), Catch::Contains("cell_size is -1"));
  p = {};
  p.empty_probability = 1.0;
  CHECK_THROWS_WITH(sample_scene(p), Catch::Contains("empty_probability"));
  p = {};
  p.box.max.x = p.box.min.x;
  CHECK_THROWS_WITH(sample_scene(p), Catch::Contains("box.min[0] must be below box.max[0]"));
  p = {};
  p.cell_size = 1e-4;
  CHECK_THROWS_WITH(sample_scene(p), Catch::Contains("more than 5e7 cells"));
}
