// validate(Scene) keeps its ids in a table for 0 .. n + 1023 and a hash map beyond: both halves
// must find duplicates (naming the first use), and the start, goal and path ids.
#include <brachiate/brachiate.hpp>

#include <catch2/catch.hpp>
#include <string>

using namespace brachiate;

namespace {
Scene line_of(std::vector<HandholdId> ids) {
  Scene s;
  for (std::size_t i = 0; i < ids.size(); ++i) s.handholds.push_back(Handhold{ids[i], {static_cast<double>(i), 0, 0}});
  s.start = ids.front();
  s.goal = ids.back();
  return s;
}
std::string refusal(const Scene& s) {
  try {
    validate(s);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("validate finds duplicate ids and the ends among small and very large ids", "[scene]") {
  CHECK(refusal(line_of({0, 1, 2, 3})).empty());
  CHECK(refusal(line_of({5, 1000000000000, 7, 3000000000000})).empty());  // ids far past the table
  CHECK_THAT(refusal(line_of({0, 1, 2, 1, 4})), Catch::Contains("handholds[3].id 1 is already used by handholds[1]"));
  CHECK_THAT(refusal(line_of({4, 1000000000000, 9, 1000000000000})),
             Catch::Contains("handholds[3].id 1000000000000 is already used by handholds[1]"));
  Scene s = line_of({2, 1000000000000, 3});
  s.goal = 2000000000000;  // not a handhold, beyond the table
  CHECK_THAT(refusal(s), Catch::Contains("goal 2000000000000 is not the id of any handhold"));
  s.goal = 1000000000000;
  s.path = std::vector<HandholdId>{2, 3, 1000000000000};
  CHECK(refusal(s).empty());
  s.path = std::vector<HandholdId>{2, 999999999999, 1000000000000};
  CHECK_THAT(refusal(s), Catch::Contains("path[1] 999999999999 is not the id of any handhold"));
  CHECK_THAT(refusal(line_of({0, -3, 2})), Catch::Contains("handholds[1].id is -3; ids must be 0 or more"));
  // A bad field after a clean run of handholds is still named, with its index.
  Scene big = line_of(std::vector<HandholdId>(200000, 0));
  for (std::size_t i = 0; i < big.handholds.size(); ++i) big.handholds[i].id = static_cast<HandholdId>(i);
  big.start = 0;
  big.goal = 199999;
  for (auto& h : big.handholds) h.position = {static_cast<double>(h.id % 1000), static_cast<double>(h.id / 1000), 0};
  CHECK(refusal(big).empty());
  big.handholds[150000].radius = 0.0;
  CHECK_THAT(refusal(big), Catch::Contains("handholds[150000].radius is 0 m"));
}
