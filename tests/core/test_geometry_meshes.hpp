#pragma once
// Small meshes and files for the geometry tests: boxes and closed cylinders of known size, and
// writers for each mesh format brachiate reads (so the tests need no data files), and refusal().
#include <brachiate/error.hpp>
#include <brachiate/geometry.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

namespace geometry_test {

using brachiate::Triangle;
using brachiate::Vec3;

// The message of the InvalidArgument that f throws, or "(not refused)".
inline std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const brachiate::InvalidArgument& e) {
    return e.what();
  }
  return "(not refused)";
}

struct Mesh {
  std::vector<Vec3> v;
  std::vector<Triangle> t;
};

// An axis-aligned box, faces outward.
inline Mesh box(const Vec3& lo, const Vec3& hi) {
  Mesh m;
  for (int i = 0; i < 8; ++i) m.v.push_back({i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z});
  const std::uint32_t q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (auto& f : q) {
    m.t.push_back({f[0], f[1], f[2]});
    m.t.push_back({f[0], f[2], f[3]});
  }
  return m;
}

// A closed cylinder of `radius` from a to b: `sides` around, `rings` + 1 rings along, capped by
// a fan round a centre vertex at each end.
inline Mesh cylinder(const Vec3& a, const Vec3& b, double radius, int sides = 32, int rings = 16) {
  Mesh m;
  const Vec3 axis = glm::normalize(b - a);
  const Vec3 u = glm::normalize(glm::cross(axis, std::abs(axis.z) < 0.9 ? Vec3{0, 0, 1} : Vec3{1, 0, 0}));
  const Vec3 w = glm::cross(axis, u);
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s < sides; ++s) {
      const double phi = 2 * std::numbers::pi * s / sides;
      m.v.push_back(a + (b - a) * (double(r) / rings) + radius * (std::cos(phi) * u + std::sin(phi) * w));
    }
  auto at = [&](int r, int s) { return static_cast<std::uint32_t>(r * sides + (s % sides)); };
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < sides; ++s) {
      m.t.push_back({at(r, s), at(r, s + 1), at(r + 1, s + 1)});
      m.t.push_back({at(r, s), at(r + 1, s + 1), at(r + 1, s)});
    }
  const auto ca = static_cast<std::uint32_t>(m.v.size());
  m.v.push_back(a);
  const auto cb = static_cast<std::uint32_t>(m.v.size());
  m.v.push_back(b);
  for (int s = 0; s < sides; ++s) {
    m.t.push_back({ca, at(0, s + 1), at(0, s)});
    m.t.push_back({cb, at(rings, s), at(rings, s + 1)});
  }
  return m;
}

inline void append(Mesh& to, const Mesh& from) {
  const auto base = static_cast<std::uint32_t>(to.v.size());
  to.v.insert(to.v.end(), from.v.begin(), from.v.end());
  for (const Triangle& t : from.t) to.t.push_back({t[0] + base, t[1] + base, t[2] + base});
}

inline std::string num(double d) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", d);
  return buf;
}

inline void write_text(const std::filesystem::path& p, const std::string& s) {
  std::ofstream(p, std::ios::binary) << s;
}

inline void write_obj(const std::filesystem::path& p, const Mesh& m) {
  std::string s = "# test mesh\n";
  for (const Vec3& v : m.v) s += "v " + num(v.x) + " " + num(v.y) + " " + num(v.z) + "\n";
  for (const Triangle& t : m.t)
    s += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " + std::to_string(t[2] + 1) + "\n";
  write_text(p, s);
}

inline void write_off(const std::filesystem::path& p, const Mesh& m) {
  std::string s = "OFF\n" + std::to_string(m.v.size()) + " " + std::to_string(m.t.size()) + " 0\n";
  for (const Vec3& v : m.v) s += num(v.x) + " " + num(v.y) + " " + num(v.z) + "\n";
  for (const Triangle& t : m.t)
    s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
  write_text(p, s);
}

inline void write_ply(const std::filesystem::path& p, const Mesh& m) {
  std::string s = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(m.v.size()) +
                  "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
                  std::to_string(m.t.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const Vec3& v : m.v) s += num(v.x) + " " + num(v.y) + " " + num(v.z) + "\n";
  for (const Triangle& t : m.t)
    s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
  write_text(p, s);
}

// Binary STL: every triangle has its own three corners (the reader merges them).
inline void write_stl(const std::filesystem::path& p, const Mesh& m) {
  std::string s(80, ' ');
  auto put_u32 = [&](std::uint32_t x) { s.append(reinterpret_cast<const char*>(&x), 4); };
  auto put_f = [&](double d) {
    const float f = static_cast<float>(d);
    s.append(reinterpret_cast<const char*>(&f), 4);
  };
  put_u32(static_cast<std::uint32_t>(m.t.size()));
  for (const Triangle& t : m.t) {
    const Vec3 n = glm::normalize(glm::cross(m.v[t[1]] - m.v[t[0]], m.v[t[2]] - m.v[t[0]]));
    put_f(n.x), put_f(n.y), put_f(n.z);
    for (auto i : t) put_f(m.v[i].x), put_f(m.v[i].y), put_f(m.v[i].z);
    s.append(2, '\0');
  }
  write_text(p, s);
}

inline std::string base64(const std::string& in) {
  static const char* tab = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned n = (unsigned char)in[i] << 16 | (unsigned char)in[i + 1] << 8 | (unsigned char)in[i + 2];
    out += tab[n >> 18], out += tab[(n >> 12) & 63], out += tab[(n >> 6) & 63], out += tab[n & 63];
  }
  if (i + 1 == in.size()) {
    const unsigned n = (unsigned char)in[i] << 16;
    out += tab[n >> 18], out += tab[(n >> 12) & 63], out += "==";
  } else if (i + 2 == in.size()) {
    const unsigned n = (unsigned char)in[i] << 16 | (unsigned char)in[i + 1] << 8;
    out += tab[n >> 18], out += tab[(n >> 12) & 63], out += tab[(n >> 6) & 63], out += '=';
  }
  return out;
}

// glTF 2.0 (Y up): positions are given as glTF sees them, (x, z, -y) of the Z-up mesh, under one
// node translated by `node_translation` (glTF axes).
inline std::pair<std::string, std::string> gltf_parts(const Mesh& m, const Vec3& node_translation) {
  std::string bin;
  Vec3 lo(1e300), hi(-1e300);
  for (const Vec3& v : m.v) {
    const float f[3] = {float(v.x), float(v.z), float(-v.y)};
    bin.append(reinterpret_cast<const char*>(f), 12);
    lo = glm::min(lo, Vec3{f[0], f[1], f[2]});
    hi = glm::max(hi, Vec3{f[0], f[1], f[2]});
  }
  const std::size_t pos_bytes = bin.size();
  for (const Triangle& t : m.t) bin.append(reinterpret_cast<const char*>(t.data()), 12);
  while (bin.size() % 4) bin += '\0';
  std::string json = R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0,"translation":[)" +
                     num(node_translation.x) + "," + num(node_translation.y) + "," + num(node_translation.z) +
                     R"(]}],"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],"accessors":[)" +
                     R"({"bufferView":0,"componentType":5126,"count":)" + std::to_string(m.v.size()) +
                     R"(,"type":"VEC3","min":[)" + num(lo.x) + "," + num(lo.y) + "," + num(lo.z) + R"(],"max":[)" +
                     num(hi.x) + "," + num(hi.y) + "," + num(hi.z) + "]}," +
                     R"({"bufferView":1,"componentType":5125,"count":)" + std::to_string(3 * m.t.size()) +
                     R"(,"type":"SCALAR"}],"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":)" +
                     std::to_string(pos_bytes) + R"(},{"buffer":0,"byteOffset":)" + std::to_string(pos_bytes) +
                     R"(,"byteLength":)" + std::to_string(12 * m.t.size()) + R"(}],"buffers":[{"byteLength":)" +
                     std::to_string(bin.size()) + "%URI%}]}";
  return {json, bin};
}

inline void write_gltf(const std::filesystem::path& p, const Mesh& m, const Vec3& node_translation = Vec3(0.0)) {
  auto [json, bin] = gltf_parts(m, node_translation);
  json.replace(json.find("%URI%"), 5, R"(,"uri":"data:application/octet-stream;base64,)" + base64(bin) + "\"");
  write_text(p, json);
}

inline void write_glb(const std::filesystem::path& p, const Mesh& m, const Vec3& node_translation = Vec3(0.0)) {
  auto [json, bin] = gltf_parts(m, node_translation);
  json.replace(json.find("%URI%"), 5, "");
  while (json.size() % 4) json += ' ';
  std::string s = "glTF";
  auto put = [&](std::uint32_t x) { s.append(reinterpret_cast<const char*>(&x), 4); };
  put(2);
  put(static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  put(static_cast<std::uint32_t>(json.size()));
  put(0x4E4F534A);
  s += json;
  put(static_cast<std::uint32_t>(bin.size()));
  put(0x004E4942);
  s += bin;
  write_text(p, s);
}

}  // namespace geometry_test
