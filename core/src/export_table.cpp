#include <brachiate/compliance.hpp>
#include <brachiate/error.hpp>
#include <brachiate/export.hpp>

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "atomic_file.hpp"
#include "export_gait.hpp"

namespace brachiate {

namespace {

void write_csv(const Animation& a, const std::filesystem::path& file, const std::vector<HoldTrack>& holds) {
  std::string out = "frame,time";
  for (std::size_t j = 0; j < kJointCount; ++j)
    for (const char* axis : {".x", ".y", ".z"}) out += std::string(",") + joint_name(static_cast<Joint>(j)) + axis;
  out += ",left_contact,right_contact";
  for (const HoldTrack& h : holds)
    for (const char* axis : {".x", ".y", ".z"}) out += ",hold_" + std::to_string(h.hold) + axis;
  // --- flights (issue 14): an animation with a flight says, per frame, which swing it is in,
  // that swing's gait and whether the body is in the air (frames after the last swing: settle).
  const bool flies = std::any_of(a.swings.begin(), a.swings.end(), [](const SwingRecord& r) { return r.diagnostics.release_time >= 0.0; });
  if (flies) out += ",swing,gait,in_flight";
  // --- end flights
  out += "\n";
  char buf[96];
  for (std::size_t f = 0; f < a.frames.size(); ++f) {
    std::snprintf(buf, sizeof buf, "%zu,%.9g", f, a.time(f));
    out += buf;
    for (const Vec3& p : a.frames[f].position) {
      std::snprintf(buf, sizeof buf, ",%.17g,%.17g,%.17g", p.x, p.y, p.z);
      out += buf;
    }
    out += a.frames[f].contact[0] ? ",1" : ",0";
    out += a.frames[f].contact[1] ? ",1" : ",0";
    for (const HoldTrack& h : holds) {
      const Vec3& p = h.position[f];
      std::snprintf(buf, sizeof buf, ",%.17g,%.17g,%.17g", p.x, p.y, p.z);
      out += buf;
    }
    if (flies) {  // --- flights (issue 14)
      const double t = a.time(f);
      const SwingRecord* in = nullptr;
      for (const SwingRecord& r : a.swings)
        if (t >= r.start_time - 1e-12 && t < r.start_time + r.duration - 1e-12) in = &r;
      if (in) {
        const double release = in->diagnostics.release_time;
        const bool air = release >= 0.0 && t > in->start_time + release + 1e-12;
        std::snprintf(buf, sizeof buf, ",%zu,%s,%d", in->swing.index, gait_name(detail::animated_gait(*in)), air ? 1 : 0);
        out += buf;
      } else {
        out += ",,settle,0";
      }
    }
    out += "\n";
  }
  detail::write_file_atomically(file, out);
}

void write_json(const Animation& a, const std::filesystem::path& file, const std::vector<HoldTrack>& holds) {
  using json = nlohmann::ordered_json;
  json doc;
  doc["format"] = "brachiate-animation";
  doc["version"] = 1;
  doc["fps"] = a.fps;
  doc["up"] = "z";
  doc["units"] = "m";
  json names = json::array(), parents = json::array();
  for (std::size_t j = 0; j < kJointCount; ++j) {
    names.push_back(joint_name(static_cast<Joint>(j)));
    parents.push_back(joint_parent(static_cast<Joint>(j)));
  }
  doc["joints"] = names;
  doc["parents"] = parents;
  json frames = json::array();
  for (std::size_t f = 0; f < a.frames.size(); ++f) {
    json pos = json::array();
    for (const Vec3& p : a.frames[f].position) pos.push_back({p.x, p.y, p.z});
    frames.push_back({{"time", a.time(f)}, {"positions", pos},
                      {"contact", {a.frames[f].contact[0], a.frames[f].contact[1]}}});
  }
  doc["frames"] = frames;
  json events = json::array();
  for (const ContactEvent& e : a.events)
    events.push_back({{"kind", e.kind == ContactEvent::Kind::Grasp ? "grasp" : "release"},
                      {"hand", hand_name(e.hand)}, {"hold", e.hold}, {"frame", e.frame},
                      {"time", e.time}, {"swing", e.swing}});
  doc["events"] = events;
  json swings = json::array();
  for (const SwingRecord& s : a.swings)
    swings.push_back({{"index", s.swing.index}, {"from", s.swing.from}, {"to", s.swing.to},
                      {"leading", hand_name(s.swing.leading)}, {"solver", s.solver},
                      {"start_time", s.start_time}, {"duration", s.duration},
                      {"reached", s.diagnostics.reached}, {"retries", s.diagnostics.retries},
                      {"max_constraint_error", s.diagnostics.max_constraint_error},
                      {"gait", gait_name(detail::animated_gait(s))}});  // flight (issue 14)
  // A swing animated with another gait than its own says so (the continuous fallback).
  for (std::size_t i = 0; i < a.swings.size(); ++i)
    if (!a.swings[i].diagnostics.note.empty()) {
      swings[i]["requested_gait"] = gait_name(a.swings[i].swing.gait);
      swings[i]["note"] = a.swings[i].diagnostics.note;
    }
  // --- flights (issue 14): a flying swing's release (s into the clip) and its time in the air.
  for (std::size_t i = 0; i < a.swings.size(); ++i)
    if (a.swings[i].diagnostics.release_time >= 0.0) {
      swings[i]["release_time"] = a.swings[i].start_time + a.swings[i].diagnostics.release_time;
      swings[i]["flight_time"] = a.swings[i].diagnostics.flight_time;
    }
  // --- end flights
  doc["swings"] = swings;
  if (!holds.empty()) {  // compliant holds (issue 16)
    json list = json::array();
    for (const HoldTrack& h : holds) {
      json pos = json::array();
      for (const Vec3& p : h.position) pos.push_back({p.x, p.y, p.z});
      list.push_back({{"id", h.hold}, {"rest", {h.rest.x, h.rest.y, h.rest.z}}, {"positions", pos}});
    }
    doc["holds"] = list;
  }
  detail::write_file_atomically(file, doc.dump() + "\n");
}

}  // namespace

void export_csv(const Animation& a, const std::filesystem::path& file) { write_csv(a, file, {}); }
void export_json(const Animation& a, const std::filesystem::path& file) { write_json(a, file, {}); }
void export_csv_with_holds(const Animation& a, const Scene& scene, const std::filesystem::path& file) {
  write_csv(a, file, hold_tracks(scene, a));
}
void export_json_with_holds(const Animation& a, const Scene& scene, const std::filesystem::path& file) {
  write_json(a, file, hold_tracks(scene, a));
}

}  // namespace brachiate
