#include <brachiate/error.hpp>
#include <brachiate/scene.hpp>

#include "excerpt.hpp"

#include <cmath>
#include <cstdint>
#include <sstream>
#include <unordered_map>
#include <utility>
#include <vector>

namespace brachiate {

namespace {

std::ptrdiff_t linear_index(const std::vector<Handhold>& hs, HandholdId id) {
  for (std::size_t i = 0; i < hs.size(); ++i)
    if (hs[i].id == id) return static_cast<std::ptrdiff_t>(i);
  return -1;
}

// The solvers look handholds up by id several times a swing: at 10,000 handholds the linear search
// was 9% of an editor drag step. Each thread keeps id -> index tables for the last two handhold
// vectors it looked in more than once (keyed by their storage). Scene stays a plain value with a
// public vector, so a table can go stale on any edit; every hit is checked against the vector
// (handholds[i].id == id) and anything else falls back to the linear search, which rebuilds the
// table when it finds the id. With unique ids (what validate() requires) the answer is always the
// linear search's; with duplicate ids a hit may name another handhold with the same id.
struct IdTable {
  const Handhold* data = nullptr;
  std::size_t size = 0;
  bool built = false;                   // false: seen once, not indexed yet (one-off lookups stay linear)
  std::vector<std::uint32_t> dense;     // ids 0 .. dense.size() - 1; kNone where absent
  std::unordered_map<HandholdId, std::uint32_t> sparse;  // the other ids
  static constexpr std::uint32_t kNone = UINT32_MAX;

  void build(const std::vector<Handhold>& hs) {
    built = true;
    dense.assign(hs.size() + 1024, kNone);
    sparse.clear();
    for (std::size_t i = 0; i < hs.size(); ++i) {  // the first index of an id, as the linear search
      const HandholdId id = hs[i].id;
      if (id >= 0 && static_cast<std::uint64_t>(id) < dense.size()) {
        std::uint32_t& slot = dense[static_cast<std::size_t>(id)];
        if (slot == kNone) slot = static_cast<std::uint32_t>(i);
      } else {
        sparse.emplace(id, static_cast<std::uint32_t>(i));
      }
    }
  }
  std::uint32_t find(HandholdId id) const {
    if (id >= 0 && static_cast<std::uint64_t>(id) < dense.size()) return dense[static_cast<std::size_t>(id)];
    const auto it = sparse.find(id);
    return it == sparse.end() ? kNone : it->second;
  }
};

constexpr std::size_t kIndexFrom = 64;  // below this the linear search is as quick

struct IdTables {
  IdTable t[2];
  int last = 0;  // the one used last; the other is replaced first
};

}  // namespace

std::ptrdiff_t Scene::index_of(HandholdId id) const {
  const std::size_t n = handholds.size();
  if (n < kIndexFrom || n >= IdTable::kNone) return linear_index(handholds, id);
  thread_local IdTables tables;
  IdTable* table = nullptr;
  for (int k = 0; k < 2; ++k)
    if (tables.t[k].data == handholds.data() && tables.t[k].size == n) table = &tables.t[k], tables.last = k;
  if (table && table->built) {
    const std::uint32_t i = table->find(id);
    if (i != IdTable::kNone && handholds[i].id == id) return static_cast<std::ptrdiff_t>(i);
  }
  const std::ptrdiff_t i = linear_index(handholds, id);
  if (i < 0) return i;  // an unknown id: no table would have it either
  if (!table) {         // first look into this vector: remember it, index it on the next miss
    tables.last = 1 - tables.last;
    table = &tables.t[tables.last];
    table->data = handholds.data();
    table->size = n;
    table->built = false;
    table->dense.clear();
    table->sparse.clear();
  } else {
    table->build(handholds);
  }
  return i;
}

const Handhold& Scene::handhold(HandholdId id) const {
  const auto i = index_of(id);
  if (i < 0) throw InvalidArgument("no handhold has id " + std::to_string(id));
  return handholds[static_cast<std::size_t>(i)];
}

namespace {

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw SceneError(where + ": " + what);
}

std::string fmt(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "Infinity" : "-Infinity";
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

void check_finite(const std::string& where, const std::string& field, double v) {
  if (std::isnan(v)) fail(where, field + " is NaN");
  if (std::isinf(v)) fail(where, field + " is " + fmt(v) + "; it must be a finite number");
}

void check_vec(const std::string& where, const std::string& field, const Vec3& v) {
  for (int k = 0; k < 3; ++k) check_finite(where, field + "[" + std::to_string(k) + "]", v[k]);
}

void check_range(const std::string& where, const std::string& field, double v, double lo,
                 double hi, const char* unit) {
  check_finite(where, field, v);
  if (!(v > lo) || v > hi)
    fail(where, field + " is " + fmt(v) + " " + unit + "; it must be greater than " + fmt(lo) +
                    " and at most " + fmt(hi));
}

// lo <= v <= hi, inclusive.
void check_between(const std::string& where, const std::string& field, double v, double lo, double hi,
                   const char* unit) {
  check_finite(where, field, v);
  if (!(v >= lo) || v > hi)
    fail(where, field + " is " + fmt(v) + " " + unit + "; it must be at least " + fmt(lo) + " and at most " +
                    fmt(hi));
}

void check_coordinates(const std::string& where, const std::string& field, const Vec3& v) {
  check_vec(where, field, v);
  for (int k = 0; k < 3; ++k)
    if (std::abs(v[k]) > kMaxCoordinate)
      fail(where, field + "[" + std::to_string(k) + "] is " + fmt(v[k]) + " m; coordinates must be within " +
                      fmt(kMaxCoordinate) + " m of the origin (move the scene nearer to it)");
}

}  // namespace

void validate(const Scene& scene, const std::string& where) {
  if (scene.handholds.size() < 2)
    fail(where, "handholds has " + std::to_string(scene.handholds.size()) +
                    " entries; a scene needs at least two (a start and a goal)");
  // Ids seen so far -> their index. Ids 0 .. n + 1023 (what sampling and from_arrays give) in a
  // table, a hash map for the rest (a million hash-map inserts were most of from_arrays's time).
  const std::size_t n = scene.handholds.size();
  std::vector<std::size_t> table(n + 1024, SIZE_MAX);
  std::unordered_map<HandholdId, std::size_t> map;
  auto insert = [&](HandholdId id, std::size_t i) -> std::pair<std::size_t, bool> {  // (first index, new?)
    if (id >= 0 && static_cast<std::uint64_t>(id) < table.size()) {
      std::size_t& slot = table[static_cast<std::size_t>(id)];
      if (slot != SIZE_MAX) return {slot, false};
      slot = i;
      return {i, true};
    }
    auto [it, inserted] = map.emplace(id, i);
    return {it->second, inserted};
  };
  auto seen = [&](HandholdId id) {
    if (id >= 0 && static_cast<std::uint64_t>(id) < table.size()) return table[static_cast<std::size_t>(id)] != SIZE_MAX;
    return map.count(id) > 0;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const Handhold& h = scene.handholds[i];
    // A handhold that passes every check below builds no message (animate() validates the scene
    // on every edit of a drag: at 10,000 handholds, formatting field names was most of the work).
    bool fine = h.id >= 0 && std::isfinite(h.radius) && h.radius > 0.0 && h.radius <= 1.0 && !(h.branch && *h.branch < 0) &&
                (!h.direction || std::abs(glm::length(*h.direction) - 1.0) <= 1e-6) &&
                (!h.compliance || (h.compliance->stiffness >= kMinStiffness && h.compliance->stiffness <= kMaxStiffness &&
                                   h.compliance->damping_ratio >= 0.0 && h.compliance->damping_ratio <= kMaxDampingRatio &&
                                   h.compliance->mass >= kMinHoldMass && h.compliance->mass <= kMaxHoldMass));
    for (int k = 0; k < 3; ++k) fine = fine && std::isfinite(h.position[k]) && std::abs(h.position[k]) <= kMaxCoordinate;
    if (fine && insert(h.id, i).second) continue;
    const std::string f = "handholds[" + std::to_string(i) + "]";
    if (h.id < 0) fail(where, f + ".id is " + std::to_string(h.id) + "; ids must be 0 or more");
    const auto [first, inserted] = insert(h.id, i);
    if (!inserted)
      fail(where, f + ".id " + std::to_string(h.id) + " is already used by handholds[" +
                      std::to_string(first) + "]; ids must be unique");
    check_coordinates(where, f + ".position", h.position);
    check_range(where, f + ".radius", h.radius, 0.0, 1.0, "m");
    if (h.branch && *h.branch < 0)
      fail(where, f + ".branch is " + std::to_string(*h.branch) + "; it must be 0 or more");
    if (h.direction) {
      check_vec(where, f + ".direction", *h.direction);
      const double len = glm::length(*h.direction);
      if (std::abs(len - 1.0) > 1e-6)
        fail(where, f + ".direction has length " + fmt(len) + "; it must be a unit vector (the branch's direction)");
    }
    if (h.compliance) {
      const Compliance& c = *h.compliance;
      check_between(where, f + ".compliance.stiffness", c.stiffness, kMinStiffness, kMaxStiffness, "N/m");
      check_between(where, f + ".compliance.damping_ratio", c.damping_ratio, 0.0, kMaxDampingRatio, "(of critical)");
      check_between(where, f + ".compliance.mass", c.mass, kMinHoldMass, kMaxHoldMass, "kg");
    }
  }
  if (!seen(scene.start))
    fail(where, "start " + std::to_string(scene.start) + " is not the id of any handhold");
  if (!seen(scene.goal))
    fail(where, "goal " + std::to_string(scene.goal) + " is not the id of any handhold");
  if (scene.start == scene.goal)
    fail(where, "start and goal are both handhold " + std::to_string(scene.start) +
                    "; pick two different handholds");

  const GibbonParams& g = scene.gibbon;
  check_between(where, "gibbon.mass", g.mass, kMinMass, kMaxMass, "kg");
  check_between(where, "gibbon.arm_length", g.arm_length, kMinBodyLength, kMaxBodyLength, "m");
  check_between(where, "gibbon.upper_arm_length", g.upper_arm_length, kMinBodyLength, kMaxBodyLength, "m");
  check_between(where, "gibbon.forearm_length", g.forearm_length, kMinBodyLength, kMaxBodyLength, "m");
  check_between(where, "gibbon.shoulder_width", g.shoulder_width, kMinBodyLength, kMaxBodyLength, "m");
  check_between(where, "gibbon.torso_length", g.torso_length, kMinBodyLength, kMaxBodyLength, "m");
  check_between(where, "gibbon.leg_length", g.leg_length, kMinBodyLength, kMaxBodyLength, "m");
  check_between(where, "gibbon.leap_limit", g.leap_limit, 0.0, kMaxLeapLimit, "m");
  if (g.upper_arm_length + g.forearm_length > g.arm_length)
    fail(where, "gibbon.upper_arm_length + gibbon.forearm_length is " +
                    fmt(g.upper_arm_length + g.forearm_length) +
                    " m, longer than gibbon.arm_length " + fmt(g.arm_length) +
                    " m (body centre to hand); shorten the arm segments or raise arm_length");

  check_vec(where, "world.gravity", scene.world.gravity);
  const double g_len = glm::length(scene.world.gravity);
  if (!(g_len >= kMinGravity) || g_len > kMaxGravity)
    fail(where, "world.gravity has magnitude " + fmt(g_len) + " m/s^2; it must be at least " + fmt(kMinGravity) +
                    " and at most " + fmt(kMaxGravity) + " (Earth's is 9.81)");
  if (scene.world.bounds) {
    check_coordinates(where, "world.bounds.min", scene.world.bounds->min);
    check_coordinates(where, "world.bounds.max", scene.world.bounds->max);
    for (int k = 0; k < 3; ++k)
      if (!(scene.world.bounds->min[k] < scene.world.bounds->max[k]))
        fail(where, "world.bounds.min[" + std::to_string(k) + "] is not below world.bounds.max[" +
                        std::to_string(k) + "]; the box must have a positive size");
  }

  for (std::size_t i = 0; i < scene.geometry.size(); ++i) {
    const GeometryReference& r = scene.geometry[i];
    const std::string f = "geometry[" + std::to_string(i) + "]";
    if (r.path.empty()) fail(where, f + ".path is empty; give the mesh file, relative to the scene file");
    for (std::size_t k = 0; k < r.path.size();) {
      const std::size_t len = detail::utf8_sequence(r.path, k);
      if (len == 0) fail(where, f + ".path \"" + detail::excerpt(r.path) + "\" is not UTF-8 (a scene file is UTF-8 text)");
      k += len;
    }
    for (int c = 0; c < 4; ++c)
      for (int k = 0; k < 4; ++k)
        if (!std::isfinite(r.transform[c][k]))
          fail(where, f + ".transform[" + std::to_string(k) + "][" + std::to_string(c) + "] is not a finite number");
    if (r.transform[0][3] != 0.0 || r.transform[1][3] != 0.0 || r.transform[2][3] != 0.0 || r.transform[3][3] != 1.0)
      fail(where, f + ".transform's last row is not 0 0 0 1; it must be an affine transform");
  }

  if (scene.path) {
    const auto& p = *scene.path;
    if (p.size() < 2) fail(where, "path has fewer than two handholds; a path needs a start and a goal");
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!seen(p[i]))
        fail(where, "path[" + std::to_string(i) + "] " + std::to_string(p[i]) +
                        " is not the id of any handhold");
    if (p.front() != scene.start) fail(where, "path[0] is not the start handhold");
    if (p.back() != scene.goal) fail(where, "the last entry of path is not the goal handhold");
  }
}

}  // namespace brachiate
