#include <brachiate/error.hpp>
#include <brachiate/scene_io.hpp>

#include "atomic_file.hpp"
#include "excerpt.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>

namespace brachiate {
namespace {

using json = nlohmann::json;
using ojson = nlohmann::ordered_json;

// Walks a parsed document and refuses anything the format does not allow, naming the place.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw SceneError(source_ + ": " + (where.empty() ? what : where + " " + what));
  }

  static const char* type_name(const json& v) {
    switch (v.type()) {
      case json::value_t::null: return "null";
      case json::value_t::boolean: return "a boolean";
      case json::value_t::string: return "a string";
      case json::value_t::array: return "an array";
      case json::value_t::object: return "an object";
      case json::value_t::number_float:
      case json::value_t::number_integer:
      case json::value_t::number_unsigned: return "a number";
      default: return "not a JSON value";
    }
  }

  // A value as a message may show it: strings and numbers cut to an excerpt, containers by size.
  static std::string shown(const json& v) {
    if (v.is_string()) return "\"" + detail::excerpt(v.get_ref<const std::string&>()) + "\"";
    if (v.is_array() || v.is_object())
      return std::string(type_name(v)) + " of " + std::to_string(v.size()) + " entries";
    return detail::excerpt(v.dump());
  }

  void expect_object(const json& v, const std::string& where,
                     std::initializer_list<const char*> allowed) const {
    if (!v.is_object()) fail(where, std::string("must be an object, not ") + type_name(v));
    for (auto it = v.begin(); it != v.end(); ++it) {
      bool ok = false;
      for (const char* a : allowed) ok = ok || it.key() == a;
      if (!ok) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(where.empty() ? "" : where, "has an unknown field \"" + detail::excerpt(it.key()) +
                                             "\"; the allowed fields are " + list);
      }
    }
  }

  const json& require(const json& obj, const char* key, const std::string& where) const {
    auto it = obj.find(key);
    if (it == obj.end()) fail(where, std::string("is missing the required field \"") + key + "\"");
    return *it;
  }

  double number(const json& v, const std::string& where) const {
    if (!v.is_number()) fail(where, std::string("must be a number, not ") + type_name(v));
    const double d = v.get<double>();
    if (std::isnan(d)) fail(where, "is NaN");
    if (std::isinf(d)) fail(where, "is not finite (too large for a double)");
    return d;
  }

  std::int64_t integer(const json& v, const std::string& where) const {
    if (v.is_number_unsigned()) {
      if (v.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX))
        fail(where, "is too large for an id");
      return static_cast<std::int64_t>(v.get<std::uint64_t>());
    }
    if (v.is_number_integer()) return v.get<std::int64_t>();
    if (v.is_number_float()) fail(where, "must be a whole number, not " + shown(v));
    fail(where, std::string("must be an integer, not ") + type_name(v));
  }

  Vec3 vec3(const json& v, const std::string& where) const {
    if (!v.is_array()) fail(where, std::string("must be an array of 3 numbers, not ") + type_name(v));
    if (v.size() != 3)
      fail(where, "has " + std::to_string(v.size()) + " entries; it must have 3 (x, y, z)");
    Vec3 out;
    for (int k = 0; k < 3; ++k) out[k] = number(v[k], where + "[" + std::to_string(k) + "]");
    return out;
  }

  double optional_number(const json& obj, const char* key, const std::string& where,
                         double fallback) const {
    auto it = obj.find(key);
    return it == obj.end() ? fallback : number(*it, where + "." + key);
  }

 private:
  std::string source_;
};

Scene read_scene(const json& doc, const Reader& r) {
  if (!doc.is_object()) r.expect_object(doc, "the top level", {});
  const json& format = r.require(doc, "format", "the top level");
  if (!format.is_string() || format.get<std::string>() != "brachiate-scene")
    r.fail("format", "is " + Reader::shown(format) + "; a scene file has \"format\": \"brachiate-scene\"");
  const json& version = r.require(doc, "version", "the top level");
  const auto v = r.integer(version, "version");
  // --- version 2 (editor engineer's part): "plan" and "editor" are read by scene_document.cpp;
  // version 1 files have neither.
  if (v < 1 || v > kSceneFormatVersion)
    r.fail("version", "is " + std::to_string(v) + "; this brachiate reads versions 1 to " +
                          std::to_string(kSceneFormatVersion) + " (update brachiate to open it)");
  // --- version 3 (geometry, issue 15): "geometry" (meshes by path relative to the scene file)
  // and each handhold's "direction".
  if (v >= 3)
    r.expect_object(doc, "the top level",
                    {"format", "version", "handholds", "start", "goal", "gibbon", "world", "path", "plan", "editor",
                     "geometry"});
  // --- end of the version 3 part
  else if (v >= 2)
    r.expect_object(doc, "the top level",
                    {"format", "version", "handholds", "start", "goal", "gibbon", "world", "path", "plan", "editor"});
  else
    r.expect_object(doc, "the top level",
                    {"format", "version", "handholds", "start", "goal", "gibbon", "world", "path"});
  // --- end of the version 2 part

  Scene s;
  const json& hs = r.require(doc, "handholds", "the top level");
  if (!hs.is_array()) r.fail("handholds", std::string("must be an array, not ") + Reader::type_name(hs));
  s.handholds.reserve(hs.size());
  for (std::size_t i = 0; i < hs.size(); ++i) {
    const std::string f = "handholds[" + std::to_string(i) + "]";
    const json& h = hs[i];
    if (v >= 4) r.expect_object(h, f, {"id", "position", "radius", "branch", "direction", "compliance"});
    else if (v >= 3) r.expect_object(h, f, {"id", "position", "radius", "branch", "direction"});
    else r.expect_object(h, f, {"id", "position", "radius", "branch"});
    Handhold hh;
    hh.id = r.integer(r.require(h, "id", f), f + ".id");
    hh.position = r.vec3(r.require(h, "position", f), f + ".position");
    hh.radius = r.optional_number(h, "radius", f, hh.radius);
    if (auto it = h.find("branch"); it != h.end() && !it->is_null())
      hh.branch = r.integer(*it, f + ".branch");
    if (auto it = h.find("direction"); it != h.end() && !it->is_null())
      hh.direction = r.vec3(*it, f + ".direction");
    // --- version 4 (compliant branches, issue 16): "compliance": {"stiffness" N/m, and optional
    // "damping_ratio", "mass" kg}; absent or null is a rigid hold.
    if (auto it = h.find("compliance"); it != h.end() && !it->is_null()) {
      const std::string fc = f + ".compliance";
      r.expect_object(*it, fc, {"stiffness", "damping_ratio", "mass"});
      Compliance c;
      c.stiffness = r.number(r.require(*it, "stiffness", fc), fc + ".stiffness");
      c.damping_ratio = r.optional_number(*it, "damping_ratio", fc, c.damping_ratio);
      c.mass = r.optional_number(*it, "mass", fc, c.mass);
      hh.compliance = c;
    }
    // --- end of the version 4 part
    s.handholds.push_back(hh);
  }
  s.start = r.integer(r.require(doc, "start", "the top level"), "start");
  s.goal = r.integer(r.require(doc, "goal", "the top level"), "goal");

  if (auto it = doc.find("gibbon"); it != doc.end()) {
    const json& g = *it;
    r.expect_object(g, "gibbon", {"mass", "arm_length", "upper_arm_length", "forearm_length",
                                  "shoulder_width", "torso_length", "leg_length", "leap_limit"});
    GibbonParams& p = s.gibbon;
    p.mass = r.optional_number(g, "mass", "gibbon", p.mass);
    p.arm_length = r.optional_number(g, "arm_length", "gibbon", p.arm_length);
    p.upper_arm_length = r.optional_number(g, "upper_arm_length", "gibbon", p.upper_arm_length);
    p.forearm_length = r.optional_number(g, "forearm_length", "gibbon", p.forearm_length);
    p.shoulder_width = r.optional_number(g, "shoulder_width", "gibbon", p.shoulder_width);
    p.torso_length = r.optional_number(g, "torso_length", "gibbon", p.torso_length);
    p.leg_length = r.optional_number(g, "leg_length", "gibbon", p.leg_length);
    p.leap_limit = r.optional_number(g, "leap_limit", "gibbon", p.leap_limit);
  }
  if (auto it = doc.find("world"); it != doc.end()) {
    const json& w = *it;
    if (v >= 4) r.expect_object(w, "world", {"gravity", "bounds", "branches"});  // version 4: issue 16
    else r.expect_object(w, "world", {"gravity", "bounds"});
    if (auto b = w.find("branches"); b != w.end()) {
      if (!b->is_boolean()) r.fail("world.branches", std::string("must be true or false, not ") + Reader::type_name(*b));
      s.world.branches = b->get<bool>();
    }
    if (auto g = w.find("gravity"); g != w.end()) s.world.gravity = r.vec3(*g, "world.gravity");
    if (auto b = w.find("bounds"); b != w.end() && !b->is_null()) {
      r.expect_object(*b, "world.bounds", {"min", "max"});
      Bounds bb;
      bb.min = r.vec3(r.require(*b, "min", "world.bounds"), "world.bounds.min");
      bb.max = r.vec3(r.require(*b, "max", "world.bounds"), "world.bounds.max");
      s.world.bounds = bb;
    }
  }
  if (auto it = doc.find("geometry"); it != doc.end() && !it->is_null()) {
    if (!it->is_array()) r.fail("geometry", std::string("must be an array of meshes, not ") + Reader::type_name(*it));
    for (std::size_t i = 0; i < it->size(); ++i) {
      const std::string f = "geometry[" + std::to_string(i) + "]";
      const json& g = (*it)[i];
      r.expect_object(g, f, {"path", "transform", "allow_open"});
      GeometryReference ref;
      const json& path = r.require(g, "path", f);
      if (!path.is_string()) r.fail(f + ".path", std::string("must be a string, not ") + Reader::type_name(path));
      ref.path = path.get<std::string>();
      if (auto t = g.find("transform"); t != g.end() && !t->is_null()) {
        // Four rows of four numbers, as a matrix is written; glm keeps columns.
        if (!t->is_array() || t->size() != 4)
          r.fail(f + ".transform", "must be 4 rows of 4 numbers (a 4x4 matrix, row by row)");
        for (int row = 0; row < 4; ++row) {
          const json& rv = (*t)[static_cast<std::size_t>(row)];
          const std::string rf = f + ".transform[" + std::to_string(row) + "]";
          if (!rv.is_array() || rv.size() != 4) r.fail(rf, "must be a row of 4 numbers");
          for (int c = 0; c < 4; ++c)
            ref.transform[c][row] = r.number(rv[static_cast<std::size_t>(c)], rf + "[" + std::to_string(c) + "]");
        }
      }
      if (auto o = g.find("allow_open"); o != g.end()) {
        if (!o->is_boolean()) r.fail(f + ".allow_open", std::string("must be true or false, not ") + Reader::type_name(*o));
        ref.allow_open = o->get<bool>();
      }
      s.geometry.push_back(std::move(ref));
    }
  }
  if (auto it = doc.find("path"); it != doc.end() && !it->is_null()) {
    if (!it->is_array()) r.fail("path", std::string("must be an array of handhold ids, not ") +
                                            Reader::type_name(*it));
    std::vector<HandholdId> p;
    for (std::size_t i = 0; i < it->size(); ++i)
      p.push_back(r.integer((*it)[i], "path[" + std::to_string(i) + "]"));
    s.path = std::move(p);
  }
  return s;
}

std::string line_col(std::string_view text, std::size_t byte) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i + 1 < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

// Builds the document from nlohmann's SAX events, so that the reader can refuse what the DOM
// parser would accept or report without a place: nesting beyond kMaxSceneNesting (a message
// built from such a value recursed until the stack overflowed), a field given twice (the DOM
// parser keeps the last), and a number beyond double range (reported with no field or line).
class DocumentBuilder {
 public:
  using number_integer_t = json::number_integer_t;
  using number_unsigned_t = json::number_unsigned_t;
  using number_float_t = json::number_float_t;
  using string_t = json::string_t;
  using binary_t = json::binary_t;

  bool null() { return put(json(nullptr)); }
  bool boolean(bool v) { return put(json(v)); }
  bool number_integer(number_integer_t v) { return put(json(v)); }
  bool number_unsigned(number_unsigned_t v) { return put(json(v)); }
  bool number_float(number_float_t v, const string_t&) { return put(json(v)); }
  bool string(string_t& v) { return put(json(std::move(v))); }
  bool binary(binary_t& v) { return put(json::binary(std::move(v))); }
  bool start_object(std::size_t) { return open(json::value_t::object); }
  bool start_array(std::size_t) { return open(json::value_t::array); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool key(string_t& k) {
    Frame& f = stack_.back();
    if (f.value->contains(k)) {
      f.key = std::move(k);
      problem_ = path() + " appears twice; each field may be given once";
      return false;
    }
    f.key = std::move(k);
    return true;
  }
  bool parse_error(std::size_t position, const std::string& token, const nlohmann::detail::exception& e) {
    error_position_ = position;
    error_token_ = token;
    error_id_ = e.id;
    error_what_ = e.what();
    error_path_ = path();
    return false;
  }

  json& root() { return root_; }
  const std::string& problem() const { return problem_; }
  int error_id() const { return error_id_; }
  std::size_t error_position() const { return error_position_; }
  const std::string& error_token() const { return error_token_; }
  const std::string& error_what() const { return error_what_; }
  const std::string& error_path() const { return error_path_; }

 private:
  struct Frame {
    json* value;
    std::string key;  // of the member being read, in an object
  };

  json* place(json&& v) {
    if (stack_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    Frame& f = stack_.back();
    if (f.value->is_array()) {
      f.value->push_back(std::move(v));
      return &f.value->back();  // stays valid: nothing is added to this array until it closes
    }
    json& slot = (*f.value)[f.key];
    slot = std::move(v);
    return &slot;
  }
  bool put(json&& v) {
    place(std::move(v));
    return true;
  }
  bool open(json::value_t t) {
    if (stack_.size() >= static_cast<std::size_t>(kMaxSceneNesting)) {
      std::string where = path();
      if (where.size() > 60) where = where.substr(0, 60) + "...";
      problem_ = (where.empty() ? std::string("the document") : where) + " is nested deeper than " +
                 std::to_string(kMaxSceneNesting) + " levels (a scene file nests at most 4)";
      return false;
    }
    stack_.push_back({place(json(t)), {}});
    return true;
  }
  bool close() {
    stack_.pop_back();
    return true;
  }
  // The place of the value being read now: "handholds[3].position[2]".
  std::string path() const {
    std::string p;
    for (std::size_t i = 0; i < stack_.size(); ++i) {
      const Frame& f = stack_[i];
      if (f.value->is_array()) {
        std::size_t index = f.value->size();
        if (i + 1 < stack_.size() && index > 0) --index;  // the open child is already in place
        p += "[" + std::to_string(index) + "]";
      } else if (!f.key.empty()) {
        p += (p.empty() ? "" : ".") + detail::excerpt(f.key);
      }
    }
    return p;
  }

  json root_;
  std::vector<Frame> stack_;
  std::string problem_;
  int error_id_ = 0;
  std::size_t error_position_ = 0;
  std::string error_token_, error_what_, error_path_;
};

// Offset of the first byte that is not part of valid UTF-8, or npos.
std::size_t first_non_utf8(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    if (static_cast<unsigned char>(text[i]) < 0x80) {
      ++i;
      continue;
    }
    const std::size_t n = detail::utf8_sequence(text, i);
    if (n == 0) return i;
    i += n;
  }
  return std::string_view::npos;
}

json parse_document(std::string_view text, const std::string& source) {
  if (auto bad = first_non_utf8(text); bad != std::string_view::npos) {
    static const char* hex = "0123456789abcdef";
    const auto c = static_cast<unsigned char>(text[bad]);
    throw SceneError(source + ": is not valid JSON at " + line_col(text, bad + 1) + ": byte 0x" + hex[c >> 4] +
                     hex[c & 15] + " is not UTF-8 (a scene file is UTF-8 text)");
  }
  DocumentBuilder b;
  bool ok = false;
  try {
    ok = json::sax_parse(text.begin(), text.end(), &b);
  } catch (const json::exception& e) {
    throw SceneError(source + ": is not valid JSON: " + detail::excerpt(e.what(), 200));
  }
  if (ok) return std::move(b.root());
  if (!b.problem().empty()) throw SceneError(source + ": " + b.problem());
  const std::string where = b.error_path().empty() ? "" : " (in " + b.error_path() + ")";
  if (b.error_id() == 406) {
    const std::size_t start =
        b.error_position() > b.error_token().size() ? b.error_position() - b.error_token().size() : 0;
    throw SceneError(source + ": " + (b.error_path().empty() ? "the document" : b.error_path()) + " at " +
                     line_col(text, start + 1) + ": number overflow parsing '" + detail::excerpt(b.error_token()) +
                     "'; it is too large for a double, write a finite number");
  }
  std::string why = b.error_what();
  if (auto p = why.find("syntax error"); p != std::string::npos) why = why.substr(p);
  else if (auto q = why.find(": "); q != std::string::npos) why = why.substr(q + 2);
  if (auto r = why.find("; last read: '"); r != std::string::npos)
    why = why.substr(0, r) + "; last read: '" + detail::excerpt(b.error_token()) + "'";
  why = detail::excerpt(why, 240);
  throw SceneError(source + ": is not valid JSON at " + line_col(text, b.error_position()) + where + ": " + why +
                   " (NaN and Infinity are not JSON; write numbers)");
}

ojson vec_json(const Vec3& v) { return ojson::array({v.x, v.y, v.z}); }

}  // namespace

Scene parse_scene(std::string_view text, const std::string& source) {
  if (text.size() > kMaxSceneFileBytes)
    throw SceneError(source + ": is " + std::to_string(text.size() >> 20) +
                     " MiB, larger than the " + std::to_string(kMaxSceneFileBytes >> 20) +
                     " MiB limit for scene files");
  bool blank = true;
  for (char c : text) blank = blank && (c == ' ' || c == '\n' || c == '\r' || c == '\t');
  if (blank) throw SceneError(source + ": is empty; a scene file is a JSON object");
  const json doc = parse_document(text, source);
  Reader r(source);
  Scene s = read_scene(doc, r);
  validate(s, source);
  return s;
}

Scene load_scene(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    throw IoError(name + ": no such file");
  if (std::filesystem::is_directory(file, ec))
    throw IoError(name + ": is a folder, not a scene file");
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) throw IoError(name + ": cannot read its size: " + ec.message());
  if (size > kMaxSceneFileBytes)
    throw SceneError(name + ": is " + std::to_string(size >> 20) + " MiB, larger than the " +
                     std::to_string(kMaxSceneFileBytes >> 20) + " MiB limit for scene files");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw IoError(name + ": cannot be opened for reading: " + std::strerror(errno));
  std::string text(size, '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::size_t>(in.gcount()) != size)
    throw IoError(name + ": could not be read to the end");
  return parse_scene(text, name);
}

std::string scene_to_json(const Scene& scene, int indent) {
  // Handholds go one per line, so a scene of many holds stays readable and diffable.
  ojson head;
  head["format"] = "brachiate-scene";
  // The lowest version that holds the scene: a scene with no compliant hold stays readable by a
  // brachiate that reads version 3.
  bool v4 = !scene.world.branches;
  for (const Handhold& h : scene.handholds) v4 = v4 || h.compliance.has_value();
  head["version"] = v4 ? 4 : 3;  // 5 (the plan's gaits, issue 14): scene_document.cpp
  head["start"] = scene.start;
  head["goal"] = scene.goal;
  const GibbonParams& g = scene.gibbon;
  head["gibbon"] = {{"mass", g.mass},
                    {"arm_length", g.arm_length},
                    {"upper_arm_length", g.upper_arm_length},
                    {"forearm_length", g.forearm_length},
                    {"shoulder_width", g.shoulder_width},
                    {"torso_length", g.torso_length},
                    {"leg_length", g.leg_length}};
  // Written when set, so files of scenes without flights read as before (and in older versions).
  if (g.leap_limit != GibbonParams{}.leap_limit) head["gibbon"]["leap_limit"] = g.leap_limit;
  ojson world;
  world["gravity"] = vec_json(scene.world.gravity);
  if (!scene.world.branches) world["branches"] = false;  // version 4
  if (scene.world.bounds)
    world["bounds"] = {{"min", vec_json(scene.world.bounds->min)},
                       {"max", vec_json(scene.world.bounds->max)}};
  head["world"] = world;
  if (scene.path) head["path"] = *scene.path;
  if (!scene.geometry.empty()) {
    ojson list = ojson::array();
    for (const GeometryReference& ref : scene.geometry) {
      ojson m;
      m["path"] = ref.path;
      if (ref.transform != glm::dmat4(1.0)) {
        ojson rows = ojson::array();
        for (int row = 0; row < 4; ++row)
          rows.push_back({ref.transform[0][row], ref.transform[1][row], ref.transform[2][row], ref.transform[3][row]});
        m["transform"] = rows;
      }
      if (ref.allow_open) m["allow_open"] = true;
      list.push_back(m);
    }
    head["geometry"] = list;
  }

  std::string pad(static_cast<std::size_t>(std::max(indent, 0)), ' ');
  std::string out = "{\n";
  for (auto it = head.begin(); it != head.end(); ++it) {
    out += pad + ojson(it.key()).dump() + ": " + it.value().dump() + ",\n";
  }
  out += pad + "\"handholds\": [";
  for (std::size_t i = 0; i < scene.handholds.size(); ++i) {
    const Handhold& h = scene.handholds[i];
    ojson o;
    o["id"] = h.id;
    o["position"] = vec_json(h.position);
    o["radius"] = h.radius;
    if (h.branch) o["branch"] = *h.branch;
    if (h.direction) o["direction"] = vec_json(*h.direction);
    if (h.compliance)  // version 4
      o["compliance"] = {{"stiffness", h.compliance->stiffness},
                         {"damping_ratio", h.compliance->damping_ratio},
                         {"mass", h.compliance->mass}};
    out += (i ? ",\n" : "\n") + pad + pad + o.dump();
  }
  out += "\n" + pad + "]\n}\n";
  return out;
}

void save_scene(const Scene& scene, const std::filesystem::path& file) {
  validate(scene, file.string());
  detail::write_file_atomically(file, scene_to_json(scene));
}

}  // namespace brachiate
