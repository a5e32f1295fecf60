// Compliant handholds (issue 16): the branch model, the oscillator's closed forms, the key-based
// swing about a moving hold, the scene file's fields, and rigid holds left exactly as they were.
#include <brachiate/brachiate.hpp>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <numbers>

#include "courses.hpp"

using namespace brachiate;
using Approx = Catch::Detail::Approx;

namespace {

constexpr double kPi = std::numbers::pi;

// Four holds 1.1 m apart, level: an ordinary course.
Scene level_course() {
  return testing::course({{0, 0, 5}, {1.1, 0, 5}, {2.2, 0.1, 5}, {3.3, 0, 5.05}, {4.4, 0.05, 5}});
}

Scene compliant(Scene s, double k, double zeta = 0.1, double mass = 0.5) {
  for (Handhold& h : s.handholds) h.compliance = Compliance{k, zeta, mass};
  return s;
}

bool same_frames(const Animation& a, const Animation& b) {
  if (a.frames.size() != b.frames.size()) return false;
  for (std::size_t f = 0; f < a.frames.size(); ++f)
    for (std::size_t j = 0; j < kJointCount; ++j) {
      if (std::memcmp(&a.frames[f].position[j], &b.frames[f].position[j], sizeof(Vec3)) != 0) return false;
      if (std::memcmp(&a.frames[f].rotation[j], &b.frames[f].rotation[j], sizeof(Quat)) != 0) return false;
    }
  return true;
}

// m x'' + c x' + k x = 0 by classical Runge-Kutta: the reference for the closed form.
HoldState rk4(const Compliance& c, HoldState s, double t, double dt) {
  const double w = natural_frequency(c), z = c.damping_ratio;
  auto acc = [&](double x, double v) { return -w * w * x - 2 * z * w * v; };
  const int n = static_cast<int>(std::round(t / dt));
  for (int i = 0; i < n; ++i) {
    const double k1x = s.v, k1v = acc(s.x, s.v);
    const double k2x = s.v + 0.5 * dt * k1v, k2v = acc(s.x + 0.5 * dt * k1x, s.v + 0.5 * dt * k1v);
    const double k3x = s.v + 0.5 * dt * k2v, k3v = acc(s.x + 0.5 * dt * k2x, s.v + 0.5 * dt * k2v);
    const double k4x = s.v + dt * k3v, k4v = acc(s.x + dt * k3x, s.v + dt * k3v);
    s.x += dt / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    s.v += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
  return s;
}

}  // namespace

TEST_CASE("a cantilever branch: k = 3 E I / L^3, the tapered integral agrees on a uniform one", "[compliance]") {
  const WoodParams wood;
  const Compliance c = cantilever_compliance(0.02, 1.0, wood);
  const double I = kPi * std::pow(0.02, 4) / 4;
  CHECK(c.stiffness == Approx(3 * 8e9 * I).epsilon(1e-12));  // 3,016 N/m: a 5.5 kg gibbon sags it 1.8 cm
  CHECK(c.mass == Approx(33.0 / 140.0 * 900 * kPi * 0.02 * 0.02 * 1.0).epsilon(1e-12));
  CHECK(c.damping_ratio == wood.damping_ratio);
  // Twice as long: an eighth as stiff.
  CHECK(cantilever_compliance(0.02, 2.0).stiffness == Approx(c.stiffness / 8).epsilon(1e-12));

  Branch b;
  b.id = 3;
  for (int i = 0; i <= 10; ++i) {
    b.points.push_back({0.1 * i, 0, 5});
    b.radii.push_back(0.02);
  }
  const Compliance t = branch_compliance(b, {1.0, 0, 5.02}, wood);  // held on top of its tip
  CHECK(t.stiffness == Approx(c.stiffness).epsilon(1e-5));
  CHECK(t.mass == Approx(c.mass).epsilon(1e-5));
  // Held half way out it is 8 times stiffer; the outer half adds its mass.
  const Compliance half = branch_compliance(b, {0.5, 0, 5.02}, wood);
  CHECK(half.stiffness == Approx(8 * c.stiffness).epsilon(1e-5));
  // A branch tapering from 4 cm to 1 cm is stiffer than a uniform 1 cm one and softer than 4 cm.
  Branch tapered = b;
  for (int i = 0; i <= 10; ++i) tapered.radii[static_cast<std::size_t>(i)] = 0.04 - 0.003 * i;
  const double kt = branch_compliance(tapered, {1.0, 0, 5}, wood).stiffness;
  CHECK(kt > cantilever_compliance(0.01, 1.0).stiffness);
  CHECK(kt < cantilever_compliance(0.04, 1.0).stiffness);

  CHECK_THROWS_WITH(cantilever_compliance(0.0, 1.0), Catch::Contains("radius is 0; it must be in (0, 1] m"));
  CHECK_THROWS_WITH(cantilever_compliance(0.02, NAN), Catch::Contains("length is nan"));
  WoodParams bad;
  bad.youngs_modulus = -1;
  CHECK_THROWS_AS(cantilever_compliance(0.02, 1.0, bad), InvalidArgument);
}

TEST_CASE("derive_compliance: holds on known branches from the branch, point holds from their radius", "[compliance]") {
  Scene s = level_course();
  Branch b;
  b.id = 7;
  b.points = {{-1, 0, 5}, {0, 0, 5}};
  b.radii = {0.03, 0.02};
  s.handholds[0].branch = 7;
  const Scene before = s;
  CHECK(derive_compliance(s, {b}) == 1);  // only the hold on a known branch
  REQUIRE(s.handholds[0].compliance);
  CHECK(s.handholds[0].compliance->stiffness == Approx(branch_compliance(b, s.handholds[0].position).stiffness));
  CHECK_FALSE(s.handholds[1].compliance);
  CHECK(derive_compliance(s, {b}, {}, 1.5) == s.handholds.size());
  CHECK(s.handholds[2].compliance->stiffness == Approx(cantilever_compliance(0.03, 1.5).stiffness));
  Scene t = before;
  CHECK_THROWS_WITH(derive_compliance(t, {b}, {}, -1.0), Catch::Contains("point_length is -1"));
  CHECK(t == before);
}

TEST_CASE("the free sway is the damped oscillator's: RK4 to 1e-9 m, its period to 1e-9 s", "[compliance]") {
  for (double zeta : {0.0, 0.05, 0.3, 1.0, 2.5}) {
    const Compliance c{400.0, zeta, 1.2};
    const HoldState s0{0.1, -0.4};
    for (double t : {0.013, 0.21, 0.8, 2.0}) {
      const HoldState a = free_sway(c, s0, t), b = rk4(c, s0, t, 1e-5);
      CHECK(a.x == Approx(b.x).margin(1e-9));
      CHECK(a.v == Approx(b.v).margin(1e-8));
    }
  }
  // Successive upward zero crossings of the closed form (found by bisection) are one damped period apart.
  const Compliance c{400.0, 0.08, 1.2};
  const double T = damped_period(c);
  CHECK(T == Approx(2 * kPi / (std::sqrt(400 / 1.2) * std::sqrt(1 - 0.08 * 0.08))).epsilon(1e-15));
  auto crossing = [&](double lo, double hi) {  // x goes from - to + in [lo, hi]
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (free_sway(c, {0.05, 0}, mid).x < 0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  // x0 > 0, v0 = 0: the first upward crossing is after the trough, at about 3/4 of a period.
  const double t1 = crossing(0.5 * T, T), t2 = crossing(1.5 * T, 2 * T), t3 = crossing(2.5 * T, 3 * T);
  CHECK(t2 - t1 == Approx(T).margin(1e-9));
  CHECK(t3 - t2 == Approx(T).margin(1e-9));
  // Each period the amplitude falls by exp(-2 pi zeta / sqrt(1 - zeta^2)).
  const double ratio = free_sway(c, {0.05, 0}, 2 * T).x / free_sway(c, {0.05, 0}, T).x;
  CHECK(ratio == Approx(std::exp(-2 * kPi * 0.08 / std::sqrt(1 - 0.08 * 0.08))).epsilon(1e-12));
  CHECK(std::isinf(damped_period(Compliance{400.0, 1.0, 1.2})));
}

TEST_CASE("held, a compliant hold sags m g / k under the gibbon: the key-based hand on it to 1e-6 m", "[compliance]") {
  const double k = 1500.0;
  const Scene s = compliant(level_course(), k);
  const KeyframeSolver solver;
  const Animation anim = animate(s, testing::all_ids(s), solver);
  REQUIRE(complete(anim));
  const double m = s.gibbon.mass, g = 9.81;
  const double sag = m * g / k;  // 3.6 cm
  CHECK(sag == Approx(static_sag(*s.handholds[0].compliance, m, g)).epsilon(1e-15));
  const Compliance& c = *s.handholds[1].compliance;
  const double tau = load_time(c, m);
  REQUIRE(tau < 0.5 * anim.swings[1].duration);
  int loaded_frames = 0;
  double worst_model = 0.0, worst_reach = 0.0;
  for (std::size_t i = 0; i < anim.swings.size(); ++i) {
    const SwingRecord& sw = anim.swings[i];
    const Hand locked = other(sw.swing.leading);
    for (std::size_t f = 0; f < anim.frames.size(); ++f) {
      const double t = anim.time(f) - sw.start_time;
      if (t < 0 || t >= sw.duration) continue;
      const RigPose& p = anim.frames[f];
      const Vec3 hand = p.at(hand_joint(locked));
      // The model: hanging from the first hold since before the clip, each later one grasped at rest.
      const double x = i == 0 ? sag : loaded(c, m, g, {}, t).x;
      worst_model = std::max(worst_model, glm::length(hand - (sw.from_position + Vec3{0, 0, -x})));
      worst_reach = std::max(worst_reach, std::abs(glm::length(p.body() - hand) - s.gibbon.arm_length));
      if (i == 0 || t > tau) {
        CHECK(hand.z == Approx(sw.from_position.z - sag).margin(1e-6));
        ++loaded_frames;
      }
    }
    CHECK(sw.diagnostics.max_constraint_error < 1e-6);
  }
  CHECK(loaded_frames > 100);
  CHECK(worst_model < 1e-9);
  CHECK(worst_reach < 1e-6);  // the body stays one reach from the moving hold

  // The exported tracks agree with the hands, and a hold sags only while held.
  const std::vector<HoldTrack> tracks = hold_tracks(s, anim);
  REQUIRE(tracks.size() == s.handholds.size());
  const double mid = anim.swings[2].start_time + 0.5 * anim.swings[2].duration;
  const auto fm = static_cast<std::size_t>(std::round(mid * anim.fps));
  CHECK(tracks[2].displacement[fm] == Approx(sag).margin(1e-6));  // held by swing 2
  CHECK(tracks[4].displacement[fm] == 0.0);                      // not reached yet
  CHECK(std::abs(tracks[0].displacement[fm]) < sag);             // swaying back up after release
}

TEST_CASE("released, a hold sways freely: its track's period is the damped oscillator's", "[compliance]") {
  // A springy branch (k 300 N/m, 0.8 kg: 3 Hz) at 120 fps, swaying while the gibbon swings on.
  const Scene s = compliant(level_course(), 300.0, 0.05, 0.8);
  AnimateOptions opt;
  opt.fps = 120;
  const Animation anim = animate(s, testing::all_ids(s), KeyframeSolver{}, opt);
  REQUIRE(complete(anim));
  const std::vector<HoldTrack> tracks = hold_tracks(s, anim);
  const Compliance& c = *s.handholds[1].compliance;
  // Hold 1 is let go as swing 2 begins: from then on its track is the closed form, crossing zero
  // upwards (x falling through 0: it rises above rest) once a damped period.
  const double release = anim.swings[2].start_time;
  std::vector<double> crossings;
  const std::vector<double>& x = tracks[1].displacement;
  for (std::size_t f = 1; f < x.size(); ++f) {
    if (anim.time(f - 1) <= release + 1e-9) continue;
    if (x[f - 1] > 0 && x[f] <= 0) {  // linear interpolation between frames
      crossings.push_back(anim.time(f - 1) + x[f - 1] / (x[f - 1] - x[f]) / anim.fps);
    }
  }
  REQUIRE(crossings.size() >= 3);
  const double T = damped_period(c);  // 0.326 s
  for (std::size_t i = 1; i < crossings.size(); ++i) CHECK(crossings[i] - crossings[i - 1] == Approx(T).margin(1e-5));
  // At release it was at rest under the load (x = m g / k, no velocity); after that the closed form exactly.
  const auto f0 = static_cast<std::size_t>(std::ceil(release * anim.fps - 1e-9)) - 1;
  const double sag = static_sag(c, s.gibbon.mass, 9.81);
  CHECK(x[f0] == Approx(sag).margin(1e-9));
  for (std::size_t f = f0 + 1; f < x.size(); f += 7)
    CHECK(x[f] == Approx(free_sway(c, {sag, 0.0}, anim.time(f) - anim.time(f0)).x).margin(1e-9));
}

TEST_CASE("a compliant course is reached by both solvers without pops", "[compliance]") {
  // Stiff to springy: 20 kN/m (3 mm of sag) to 400 N/m (13 cm), at 30, 60 and 120 fps.
  const KeyframeSolver key;
  const PhysicsSolver physics;
  for (const SwingSolver* solver : std::initializer_list<const SwingSolver*>{&key, &physics})
  for (double k : {20000.0, 2000.0, 400.0}) {
    for (double fps : {30.0, 60.0, 120.0}) {
      CAPTURE(solver->name(), k, fps);
      const Scene s = compliant(level_course(), k);
      AnimateOptions opt;
      opt.fps = fps;
      const Animation anim = animate(s, testing::all_ids(s), *solver, opt);
      REQUIRE(complete(anim));
      // The report against the holds' tracks, at its default limits: every hand in contact on its
      // moving hold to 1 mm, no speed, step or grasp limit broken.
      const std::vector<HoldTrack> tracks = hold_tracks(s, anim);
      const MotionQuality q = quality(anim, tracks);
      INFO(q.summary());
      CHECK(q.ok());
      CHECK(q.total.locked_hand_error < 1e-3);
      CHECK(q.total.boundary_velocity_jump < 0.5);
      CHECK(q.total.max_joint_step < 0.05);
      // The same report against the holds' rest places sees the sag (the test can fail).
      const MotionQuality at_rest = quality(anim);
      CHECK(at_rest.total.locked_hand_error > 0.9 * s.gibbon.mass * 9.81 / k);
      CHECK_FALSE(at_rest.ok());
      // No hold pops either: a hold moves at most a few centimetres a 1/120 s frame.
      double hold_step = 0.0;
      for (const HoldTrack& t : tracks)
        for (std::size_t f = 1; f < t.position.size(); ++f)
          hold_step = std::max(hold_step, glm::length(t.position[f] - t.position[f - 1]) * fps / 120.0);
      CHECK(hold_step < 0.05);
    }
  }
  // The tracks must be this animation's.
  const Scene s = compliant(level_course(), 2000.0);
  const Animation anim = animate(s, testing::all_ids(s), key);
  std::vector<HoldTrack> tracks = hold_tracks(s, anim);
  CHECK(quality(s, anim).total.locked_hand_error == quality(anim, tracks).total.locked_hand_error);
  tracks[1].position.pop_back();
  CHECK_THROWS_WITH(quality(anim, tracks), Catch::Contains("the track of hold 1 has") && Catch::Contains("frames; take the tracks"));
}

TEST_CASE("rigid holds give exactly the animation they gave before compliance", "[compliance]") {
  // The same course rigid, compliant with the scene's branches switched off, and compliant only on
  // holds off the path: frame for frame, bit for bit, for both solvers.
  const Scene rigid = level_course();
  Scene off = compliant(rigid, 800.0);
  off.world.branches = false;
  Scene elsewhere = rigid;
  elsewhere.handholds.push_back({99, {0, 5, 5}, 0.03, std::nullopt, std::nullopt, Compliance{800.0, 0.1, 0.5}});
  const std::vector<HandholdId> path = testing::all_ids(rigid);
  const KeyframeSolver key;
  const PhysicsSolver physics;
  for (const SwingSolver* solver : std::initializer_list<const SwingSolver*>{&key, &physics}) {
    CAPTURE(solver->name());
    const Animation a = animate(rigid, path, *solver);
    CHECK(same_frames(a, animate(off, path, *solver)));
    CHECK(same_frames(a, animate(elsewhere, path, *solver)));
    CHECK(hold_tracks(off, a).empty());
  }
  // And a compliant scene does move, in both solvers (the comparison can fail).
  CHECK_FALSE(same_frames(animate(rigid, path, key), animate(compliant(rigid, 800.0), path, key)));
  CHECK_FALSE(same_frames(animate(rigid, path, physics), animate(compliant(rigid, 800.0), path, physics)));
}

TEST_CASE("scene files carry compliance: version 4, older files still load, bad values named", "[compliance][scene]") {
  Scene s = compliant(level_course(), 1234.5, 0.2, 0.75);
  s.handholds[3].compliance.reset();
  const std::string text = scene_to_json(s);
  CHECK(text.find("\"version\": 4") != std::string::npos);
  CHECK(parse_scene(text) == s);
  Scene off = s;
  off.world.branches = false;
  CHECK(parse_scene(scene_to_json(off)) == off);
  // Without a compliant hold the file stays version 3, which older brachiates read.
  CHECK(scene_to_json(level_course()).find("\"version\": 3") != std::string::npos);

  nlohmann::json doc = nlohmann::json::parse(text);
  doc["handholds"][0]["compliance"] = {{"stiffness", 500}};
  const Scene partial = parse_scene(doc.dump());
  CHECK(partial.handholds[0].compliance == Compliance{500.0, 0.1, 0.5});  // the documented defaults

  auto refusal = [](const nlohmann::json& d) {
    try {
      parse_scene(d.dump(), "s.json");
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  nlohmann::json v3 = doc;
  v3["version"] = 3;
  CHECK_THAT(refusal(v3), Catch::Contains("handholds[0] has an unknown field \"compliance\""));
  nlohmann::json bad = doc;
  bad["handholds"][1]["compliance"]["stiffness"] = 2;
  CHECK_THAT(refusal(bad), Catch::Contains("handholds[1].compliance.stiffness is 2 N/m; it must be at least 10 and at most 1e+09"));
  bad = doc;
  bad["handholds"][1]["compliance"]["damping_ratio"] = -0.1;
  CHECK_THAT(refusal(bad), Catch::Contains("handholds[1].compliance.damping_ratio is -0.1"));
  bad = doc;
  bad["handholds"][1]["compliance"]["mass"] = 0;
  CHECK_THAT(refusal(bad), Catch::Contains("handholds[1].compliance.mass is 0 kg"));
  bad = doc;
  bad["handholds"][1]["compliance"] = {{"mass", 1}};
  CHECK_THAT(refusal(bad), Catch::Contains("handholds[1].compliance is missing the required field \"stiffness\""));
  bad = doc;
  bad["handholds"][1]["compliance"]["spring"] = 1;
  CHECK_THAT(refusal(bad), Catch::Contains("unknown field \"spring\""));
  bad = doc;
  bad["world"]["branches"] = 1;
  CHECK_THAT(refusal(bad), Catch::Contains("world.branches must be true or false"));
  // In memory too: validate() names the field.
  Scene mem = s;
  mem.handholds[2].compliance->stiffness = NAN;
  CHECK_THROWS_WITH(validate(mem), Catch::Contains("handholds[2].compliance.stiffness is NaN"));
}

TEST_CASE("exports animate the compliant holds: a glTF node, BVH roots, CSV and JSON tracks", "[compliance][export]") {
  const Scene rigid = level_course();
  const Scene s = compliant(rigid, 1500.0);
  const Animation anim = animate(s, testing::all_ids(s), KeyframeSolver{});
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "brachiate_compliance_export";
  std::filesystem::create_directories(dir);
  auto read = [](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  // Without compliant holds the files are the scene-less exporters' byte for byte.
  const Animation plain = animate(rigid, testing::all_ids(rigid), KeyframeSolver{});
  export_bvh(plain, dir / "a.bvh");
  export_bvh_with_holds(plain, rigid, dir / "b.bvh");
  CHECK(read(dir / "a.bvh") == read(dir / "b.bvh"));
  export_csv(plain, dir / "a.csv");
  export_csv_with_holds(plain, rigid, dir / "b.csv");
  CHECK(read(dir / "a.csv") == read(dir / "b.csv"));

  export_bvh_with_holds(anim, s, dir / "h.bvh");
  const std::string bvh = read(dir / "h.bvh");
  for (int id = 0; id < 5; ++id) CHECK(bvh.find("ROOT Handhold_" + std::to_string(id) + "\n") != std::string::npos);
  // The last frame's last three values: hold 4 (the goal) in Y-up centimetres, hung from: at its
  // static sag below its rest place.
  const std::string last = bvh.substr(bvh.rfind('\n', bvh.size() - 2) + 1);
  std::istringstream row(last);
  std::vector<double> values;
  for (double v; row >> v;) values.push_back(v);
  REQUIRE(values.size() == 3 + 3 * kJointCount + 3 * 5);  // root position, every rotation, the holds
  const Vec3 goal = 100.0 * to_y_up(s.handholds[4].position);
  CHECK(values[values.size() - 3] == Approx(goal.x).margin(1e-6));
  CHECK(values[values.size() - 2] == Approx(goal.y - 100.0 * s.gibbon.mass * 9.81 / 1500.0).margin(1e-6));
  CHECK(values[values.size() - 1] == Approx(goal.z).margin(1e-6));

  export_csv_with_holds(anim, s, dir / "h.csv");
  const std::string csv = read(dir / "h.csv");
  CHECK(csv.substr(0, csv.find('\n')).find(",right_contact,hold_0.x,hold_0.y,hold_0.z,hold_1.x") != std::string::npos);
  export_json_with_holds(anim, s, dir / "h.json");
  const nlohmann::json doc = nlohmann::json::parse(read(dir / "h.json"));
  REQUIRE(doc["holds"].size() == 5);
  const std::vector<HoldTrack> tracks = hold_tracks(s, anim);
  const std::size_t mid = anim.frames.size() / 2;
  CHECK(doc["holds"][2]["positions"][mid][2].get<double>() == tracks[2].position[mid].z);

  export_gltf(anim, dir / "h.gltf", &s);
  const nlohmann::json g = nlohmann::json::parse(read(dir / "h.gltf"));
  int hold_nodes = 0, hold_channels = 0;
  for (std::size_t i = 0; i < g["nodes"].size(); ++i) {
    if (g["nodes"][i].value("name", "").rfind("Handhold_", 0) != 0) continue;
    ++hold_nodes;
    for (const auto& c : g["animations"][0]["channels"])
      if (c["target"]["node"] == i && c["target"]["path"] == "translation") ++hold_channels;
  }
  CHECK(hold_nodes == 5);
  CHECK(hold_channels == 5);
  GltfOptions only_path;
  only_path.path_only = true;
  Scene extra = s;
  extra.handholds.push_back({99, {0, 5, 5}, 0.03, std::nullopt, std::nullopt, Compliance{}});
  export_gltf(anim, dir / "p.gltf", &extra, only_path);
  CHECK(read(dir / "p.gltf").find("Handhold_99") == std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("the passive coupled system: hangs at m g / k, keeps its energy, trades it with the hold", "[compliance][physics]") {
  CoupledSystem sys;
  sys.compliance = Compliance{800.0, 0.0, 0.6};  // undamped: nothing may leave the system
  sys.rest = {0, 0, 5};
  const double M = sys.body_mass, g = 9.81;
  // Hanging still it stays still, the hold at the static sag.
  const CoupledState hang = coupled_hang(sys);
  CHECK(hang.hold.x == Approx(M * g / 800.0).epsilon(1e-15));
  const CoupledRun still = simulate_coupled(sys, hang, 5.0);
  CHECK(std::abs(still.states.back().hold.x - M * g / 800.0) < 1e-6);
  CHECK(glm::length(still.states.back().body - hang.body) < 1e-6);
  // Swinging from 40 degrees with the hold at rest (not yet loaded): the hold bounces and the
  // swing trades energy with it; the total stays.
  CoupledState s;
  const double a = 40.0 * kPi / 180;
  s.body = sys.rest + sys.length * Vec3{std::sin(a), 0, -std::cos(a)};
  const CoupledRun run = simulate_coupled(sys, s, 20.0);
  const double e0 = run.energy.front();
  double worst = 0.0, hold_peak = 0.0, spring_peak = 0.0;
  for (std::size_t i = 0; i < run.states.size(); ++i) {
    worst = std::max(worst, std::abs(run.energy[i] - e0));
    hold_peak = std::max(hold_peak, run.states[i].hold.x);
    spring_peak = std::max(spring_peak, 0.5 * 800.0 * run.states[i].hold.x * run.states[i].hold.x);
    const Vec3 pivot = sys.rest + Vec3{0, 0, -run.states[i].hold.x};
    REQUIRE(std::abs(glm::length(run.states[i].body - pivot) - sys.length) < 1e-9);  // the rod holds
  }
  const double swing = M * g * sys.length * (1 - std::cos(a));  // the swing's energy, 8.0 J
  CHECK(worst < 1e-4 * swing);
  CHECK(hold_peak > M * g / 800.0);  // it sags beyond the static sag (the swing's pull adds)
  CHECK(spring_peak > 0.05 * swing);  // and stores a part of the swing's energy
  // Deterministic: the same run twice, bit for bit.
  const CoupledRun again = simulate_coupled(sys, s, 20.0);
  CHECK(std::memcmp(&again.states.back(), &run.states.back(), sizeof(CoupledState)) == 0);
  // Damped, the hold's motion takes energy out and the energy never rises.
  sys.compliance.damping_ratio = 0.1;
  const CoupledRun damped = simulate_coupled(sys, s, 20.0);
  CHECK(damped.energy.back() < e0 - 0.01 * swing);
  CHECK_THROWS_WITH(simulate_coupled(sys, s, 1.0, 0.5), Catch::Contains("dt is 0.5; it must be in (0, 0.01] s"));
}

namespace {

// One physics swing from hanging still below a compliant hold, swung out by `angle` in the plane
// of the two holds: the body exactly one reach from the hold at its static sag.
SwingInput passive_swing(const Scene& s, const Rig& rig, double angle) {
  SwingInput in;
  in.scene = &s;
  in.rig = &rig;
  in.swing = plan_swings({s.handholds[0].id, s.handholds[1].id})[0];
  const Vec3 A = s.handholds[0].position;
  in.incoming = hanging_state(s, rig, s.handholds[0].id, other(in.swing.leading), s.handholds[1].position - A);
  const double sag = static_sag(*s.handholds[0].compliance, s.gibbon.mass, 9.81);
  in.incoming.body = A + Vec3{0, 0, -sag} + s.gibbon.arm_length * Vec3{std::sin(angle), 0, -std::cos(angle)};
  in.incoming.body_velocity = Vec3{0.0};
  in.sample_rate = 1000.0;
  return in;
}

}  // namespace

TEST_CASE("physics: a passive swing on a compliant hold is the coupled system's, body and hold to 1e-6 m", "[compliance][physics]") {
  // No controls and massless hands: the physics solver's body on its locked arm and the hold on
  // its spring are the passive coupled system, whose energy keeps (the test above).
  const Scene s = compliant(testing::course({{0, 0, 5}, {1.1, 0, 5}}), 800.0, 0.0, 0.6);
  const Rig rig = make_rig(s.gibbon);
  PhysicsSettings ps;
  ps.controls = false;
  ps.hand_mass_fraction = 0.0;
  ps.max_retries = 0;  // runs to its 6 s limit: no capture without controls
  const double angle = 40.0 * kPi / 180;
  const SwingInput in = passive_swing(s, rig, angle);
  const SwingResult r = PhysicsSolver(ps).solve(in);
  REQUIRE(r.poses.size() > 5000);
  CoupledSystem sys;
  sys.compliance = *s.handholds[0].compliance;
  sys.rest = s.handholds[0].position;
  sys.body_mass = s.gibbon.mass;
  sys.length = s.gibbon.arm_length;
  CoupledState start;
  start.body = in.incoming.body;
  start.hold.x = static_sag(sys.compliance, sys.body_mass, 9.81);
  const CoupledRun run = simulate_coupled(sys, start, 6.0, ps.time_step);
  const Hand locked = other(in.swing.leading);
  double worst_body = 0.0, worst_hold = 0.0, hold_lo = 1e9, hold_hi = -1e9;
  for (std::size_t i = 0; i < r.poses.size(); ++i) {
    const std::size_t j = static_cast<std::size_t>(std::llround(r.times[i] / ps.time_step));
    REQUIRE(j < run.states.size());
    const Vec3 hold = sys.rest + Vec3{0, 0, -run.states[j].hold.x};
    worst_body = std::max(worst_body, glm::length(r.poses[i].body() - run.states[j].body));
    worst_hold = std::max(worst_hold, glm::length(r.poses[i].at(hand_joint(locked)) - hold));
    hold_lo = std::min(hold_lo, run.states[j].hold.x);
    hold_hi = std::max(hold_hi, run.states[j].hold.x);
  }
  INFO("body " << worst_body << " m, hold " << worst_hold << " m; the hold moved " << hold_lo << " to " << hold_hi);
  CHECK(worst_body < 1e-9);  // the same integrator: rounding apart
  CHECK(worst_hold < 1e-9);
  CHECK(hold_hi - hold_lo > 0.02);  // the hold really moved (bounced by centimetres)

  // Hanging still it stays still: the hold at the static sag m g / k (6.7 cm), the body one reach
  // below it.
  const SwingResult still = PhysicsSolver(ps).solve(passive_swing(s, rig, 0.0));
  const double sag = s.gibbon.mass * 9.81 / 800.0;
  double worst_sag = 0.0;
  for (const RigPose& p : still.poses)
    worst_sag = std::max(worst_sag, std::abs(sys.rest.z - p.at(hand_joint(locked)).z - sag));
  CHECK(worst_sag < 1e-6);
  CHECK(still.outgoing.hands[static_cast<std::size_t>(locked)].position.z == Approx(sys.rest.z - sag).margin(1e-6));
  // Deterministic: the same swing twice, bit for bit.
  const SwingResult again = PhysicsSolver(ps).solve(in);
  REQUIRE(again.poses.size() == r.poses.size());
  CHECK(std::memcmp(&again.poses.back().position, &r.poses.back().position, sizeof(r.poses.back().position)) == 0);
}

TEST_CASE("blends on compliant holds keep the hand on its moving hold, without pops", "[compliance][blend]") {
  // The two solvers move a held hold differently (the key-based load model, the physics' spring):
  // the blend's hold is between them, and the report against the tracks holds at its defaults.
  for (double k : {20000.0, 2000.0, 400.0}) {
    for (double w : {0.25, 0.5, 0.75}) {
      CAPTURE(k, w);
      const Scene s = compliant(level_course(), k);
      AnimateOptions opt;
      opt.fps = 120;
      opt.default_weight = w;
      const Animation anim = animate(s, testing::all_ids(s), BlendSolver{}, opt);
      REQUIRE(complete(anim));
      const MotionQuality q = quality(s, anim);
      INFO(q.summary());
      CHECK(q.ok());
      CHECK(q.total.locked_hand_error < 1e-3);
      CHECK(q.total.boundary_velocity_jump < 0.5);
      // The held hold is where the two solvers' holds are, mixed: deeper than the key-based
      // model's static sag alone would put it only with the physics' bounce in it.
      const std::vector<HoldTrack> tracks = hold_tracks(s, anim);
      double deepest = 0.0;
      for (const HoldTrack& t : tracks)
        for (double x : t.displacement) deepest = std::max(deepest, x);
      const double sag = s.gibbon.mass * 9.81 / k;
      CHECK(deepest > sag);
      CHECK(deepest < 2.5 * sag);
    }
  }
}

TEST_CASE("the hang at the goal hangs from the moving goal hold: it sags to m g / k, the hand on it", "[compliance]") {
  const double k = 1500.0;
  const Scene s = compliant(level_course(), k);
  const double sag = s.gibbon.mass * 9.81 / k;  // 3.6 cm
  const KeyframeSolver key;
  const PhysicsSolver physics;
  const BlendSolver blend;
  for (const SwingSolver* solver : std::initializer_list<const SwingSolver*>{&key, &physics, &blend}) {
    CAPTURE(solver->name());
    AnimateOptions opt;
    opt.default_weight = 0.5;
    opt.settle = 1.5;
    const Animation anim = animate(s, testing::all_ids(s), *solver, opt);
    REQUIRE(complete(anim));
    const Hand lead = anim.swings.back().swing.leading;
    const RigPose& last = anim.frames.back();
    REQUIRE(last.contact[static_cast<std::size_t>(lead)]);
    CHECK(last.hold[static_cast<std::size_t>(lead)] == s.goal);
    const Vec3 goal = s.handhold(s.goal).position;
    // Loaded within a fifth of a second, it rests at the static sag with the hand on it.
    CHECK(goal.z - last.at(hand_joint(lead)).z == Approx(sag).margin(1e-6));
    CHECK(std::abs(glm::length(last.body() - last.at(hand_joint(lead))) - s.gibbon.arm_length) < 0.05);
    const std::vector<HoldTrack> tracks = hold_tracks(s, anim);
    CHECK(tracks.back().hold == s.goal);
    CHECK(tracks.back().displacement.back() == Approx(sag).margin(1e-6));
    const MotionQuality q = quality(s, anim);
    INFO(q.summary());
    CHECK(q.ok());
  }
}

TEST_CASE("physics: a hold bouncing the next one beyond two reaches fails the swing, never throws", "[compliance][physics]") {
  // 1.49 m apart at rest (two reaches 1.5 m); at 400 N/m the locked hold sags 13 cm and bounces
  // deeper, the next hold then out of reach for a while. The swing goes on (or fails by name).
  const Scene s = compliant(testing::course({{0, 0, 5}, {1.49, 0, 5}, {2.5, 0, 5}}), 400.0);
  Animation anim;
  REQUIRE_NOTHROW(anim = animate(s, testing::all_ids(s), PhysicsSolver{}));
  REQUIRE_FALSE(anim.swings.empty());
  if (!complete(anim)) CHECK_THAT(anim.swings.back().diagnostics.message, Catch::Contains("missed handhold"));
}

// A sag that takes the next hold beyond two reaches is lifted at the swing's apex.
TEST_CASE("key-based: a sag that leaves the next hold out of reach is lifted at the apex", "[compliance][sag]") {
  // Holds 1.48 m apart, each 0.3 m up: at rest within two reaches (1.5 m), but 400 N/m sags the
  // locked hold 13.5 cm and leaves the next one 1.51 m away.
  const Scene rigid = testing::course({{0, 0, 5}, {1.45, 0, 5.3}, {2.9, 0.05, 5.6}, {4.35, 0.1, 5.9}});
  const double k = 400.0, sag = rigid.gibbon.mass * 9.81 / k, reach = rigid.gibbon.arm_length;
  const Scene s = compliant(rigid, k);
  for (std::size_t i = 0; i + 1 < s.handholds.size(); ++i) {
    const Vec3 a = s.handholds[i].position, b = s.handholds[i + 1].position;
    REQUIRE(glm::length(b - a) < 2 * reach);
    REQUIRE(glm::length(b - (a + Vec3{0, 0, -sag})) > 2 * reach + 0.005);
  }
  for (double fps : {30.0, 60.0, 120.0}) {
    CAPTURE(fps);
    AnimateOptions opt;
    opt.fps = fps;
    const Animation anim = animate(s, testing::all_ids(s), KeyframeSolver{}, opt);
    REQUIRE(complete(anim));
    const std::vector<HoldTrack> tracks = hold_tracks(s, anim);
    const MotionQuality q = quality(anim, tracks);
    INFO(q.summary());
    CHECK(q.ok());  // the hand on its moving hold to 1 mm, no pops
    for (std::size_t i = 0; i < anim.swings.size(); ++i) {
      const SwingRecord& sw = anim.swings[i];
      const Hand locked = other(sw.swing.leading), lead = sw.swing.leading;
      // The first half of the swing the hold takes the load as before.
      double first_half = 0.0;
      std::size_t catch_frame = 0;
      for (std::size_t f = 0; f < anim.frames.size(); ++f) {
        const RigPose& p = anim.frames[f];
        const double t = anim.time(f) - sw.start_time;
        const auto L = static_cast<std::size_t>(locked), H = static_cast<std::size_t>(lead);
        if (t >= 0 && t < 0.5 * sw.duration && p.contact[L] && p.hold[L] == sw.swing.from)
          first_half = std::max(first_half, sw.from_position.z - p.at(hand_joint(locked)).z);
        if (!catch_frame && t >= 0 && p.contact[H] && p.hold[H] == sw.swing.to) catch_frame = f;
      }
      if (i == 0) CHECK(first_half == Approx(sag).margin(1e-9));  // hanging since before the clip
      CHECK(first_half > 0.8 * sag);
      // At the catch the body is one reach from the hold lifted to where the next hold is two
      // reaches away: x solves |body - (from + x down)| = reach.
      REQUIRE(catch_frame > 0);
      const Vec3 r = anim.frames[catch_frame].body() - sw.from_position;
      const double sq = std::sqrt(std::max(0.0, reach * reach - r.x * r.x - r.y * r.y));
      const double x = std::abs(-r.z + sq - 0.5 * sag) < std::abs(-r.z - sq - 0.5 * sag) ? -r.z + sq : -r.z - sq;
      CAPTURE(i, x, sag);
      CHECK(x < sag - 0.005);
      CHECK(glm::length(sw.to_position - (sw.from_position + Vec3{0, 0, -x})) == Approx(2 * reach).margin(2e-3));
    }
  }
  // A sag that leaves the next hold in reach is not lifted: the course of 1.1 m gaps sags in full.
  const Scene level = compliant(level_course(), k);
  const Animation anim = animate(level, testing::all_ids(level), KeyframeSolver{});
  const SwingRecord& sw = anim.swings[2];
  const auto end = static_cast<std::size_t>(std::floor((sw.start_time + sw.duration) * anim.fps));
  CHECK(sw.from_position.z - anim.frames[end].at(hand_joint(other(sw.swing.leading))).z == Approx(sag).margin(1e-6));
}

TEST_CASE("both solvers report where they had a compliant locked hold, through a handover too", "[compliance][blend]") {
  // 1.4 m apart: beyond the span both arms hold, so the locked hand lets go before the catch and
  // no longer shows where the hold is; 400 N/m: the physics hold bounces by centimetres.
  const Scene s = compliant(testing::course({{0, 0, 5}, {1.4, 0, 5}, {2.5, 0, 5}}), 400.0);
  const Rig rig = make_rig(s.gibbon);
  SwingInput in = testing::first_swing_input(s, rig, 240.0);
  const auto lk = static_cast<std::size_t>(other(in.swing.leading));
  const KeyframeSolver key;
  const PhysicsSolver physics;
  for (const SwingSolver* solver : std::initializer_list<const SwingSolver*>{&key, &physics}) {
    CAPTURE(solver->name());
    const SwingResult r = solver->solve(in);
    REQUIRE(r.diagnostics.reached);
    REQUIRE(r.locked_hold.size() == r.poses.size() + 1);
    double held_err = 0.0, last_held = NAN, after = 0.0;
    bool handed_over = false;
    for (std::size_t i = 0; i < r.poses.size(); ++i) {
      const RigPose& p = r.poses[i];
      if (p.contact[lk] && p.hold[lk] == 0) {
        // Exactly on it until the handover begins, within the contact tolerance after.
        const double err = std::abs(s.handholds[0].position.z - p.at(hand_joint(other(in.swing.leading))).z - r.locked_hold[i]);
        held_err = std::max(held_err, r.times[i] < r.duration - kHandoverTime ? err : std::max(0.0, err - 1e-3));
        last_held = r.locked_hold[i];
      } else if (!std::isnan(last_held)) {
        handed_over = true;
        after = std::max(after, std::abs(r.locked_hold[i] - last_held));
      }
    }
    CHECK(held_err < 1e-6);  // while held: where the hand is
    CHECK(handed_over);
    CHECK(r.locked_hold.back() == Approx(s.handholds[0].position.z - r.outgoing.hands[lk].position.z).margin(1e-12));
    if (solver == &physics) CHECK(after > 0.01);  // it bounced on after the hand let go
  }
  // Rigid: nothing to report.
  const Scene rigid = testing::course({{0, 0, 5}, {1.4, 0, 5}, {2.5, 0, 5}});
  in.scene = &rigid;
  CHECK(key.solve(in).locked_hold.empty());
  CHECK(physics.solve(in).locked_hold.empty());
}

TEST_CASE("a blend about a compliant hold passes on the body's velocity as it showed it", "[compliance][blend]") {
  // The next swing starts from the blend's outgoing state: a velocity other than the one its last
  // frames show is a pop at the grasp. 400 N/m, a gap beyond the span both arms hold (a handover).
  const Scene s = compliant(testing::course({{0, 0, 5}, {1.4, 0, 5.1}, {2.6, 0.2, 5}}), 400.0);
  const Rig rig = make_rig(s.gibbon);
  SwingInput in = testing::first_swing_input(s, rig, 480.0);
  for (double w : {0.25, 0.5, 0.75}) {
    CAPTURE(w);
    in.swing.weight = w;
    const SwingResult r = BlendSolver{}.solve(in);
    REQUIRE(r.diagnostics.reached);
    const double h = r.duration - r.times.back();
    REQUIRE(h > 0.0);
    const Vec3 shown = (r.end_pose.body() - r.poses.back().body()) / h;
    CAPTURE(shown, r.outgoing.body_velocity);
    CHECK(glm::length(r.outgoing.body_velocity - shown) < 0.02);  // 0.06-0.17 m/s mixed from the two solvers
  }
}

TEST_CASE("the hold's energy in the diagnostics: passive and undamped, gibbon + hold keeps it", "[compliance][physics][energy]") {
  // No controls, massless hands, no damping: the physics swing is the passive coupled system, so
  // the body's energy and the hold's together keep, while each alone does not.
  const Scene s = compliant(testing::course({{0, 0, 5}, {1.1, 0, 5}}), 800.0, 0.0, 0.6);
  const Rig rig = make_rig(s.gibbon);
  PhysicsSettings ps;
  ps.controls = false;
  ps.hand_mass_fraction = 0.0;
  ps.max_retries = 0;
  const double angle = 40.0 * kPi / 180;
  const SwingInput in = passive_swing(s, rig, angle);
  const SwingResult r = PhysicsSolver(ps).solve(in);
  const SwingDiagnostics& d = r.diagnostics;
  const double swing = s.gibbon.mass * 9.81 * s.gibbon.arm_length * (1 - std::cos(angle));  // 8 J
  const double sag = static_sag(*s.handholds[0].compliance, s.gibbon.mass, 9.81);
  // It starts hanging at the static sag, at rest: the spring's k x^2 / 2.
  CHECK(d.hold_energy_start == Approx(0.5 * 800.0 * sag * sag).epsilon(1e-12));
  CHECK(std::abs(d.hold_energy_end - d.hold_energy_start) > 1e-3 * swing);  // they traded
  CHECK(std::abs(d.energy_end - d.energy_start) > 1e-3 * swing);
  CHECK(std::abs((d.energy_end + d.hold_energy_end) - (d.energy_start + d.hold_energy_start)) < 1e-4 * swing);
  CHECK(d.hold_damping_loss == 0.0);

  // Frame by frame (the tracks' energies) against the body's from the frames, over the swing's
  // frames at 1 kHz (hanging still from the sagged hold, as animate() starts, nothing would move):
  // the sum keeps to the frames' differencing.
  Animation anim;
  anim.fps = in.sample_rate;
  REQUIRE(r.times.front() == 0.0);
  anim.frames = r.poses;
  REQUIRE(anim.frames.size() > 5000);  // 6 s without a catch
  const std::vector<HoldTrack> tracks = hold_tracks(s, anim);
  REQUIRE(tracks.size() == 2);
  const HoldTrack& t = tracks[0];
  REQUIRE(t.spring_energy.size() == anim.frames.size());
  auto total = [&](std::size_t f) {
    const Vec3 v = (anim.frames[f + 1].body() - anim.frames[f - 1].body()) * (0.5 * anim.fps);
    const double body = s.gibbon.mass * (0.5 * glm::dot(v, v) + 9.81 * anim.frames[f].body().z);
    return body + t.spring_energy[f] + t.kinetic_energy[f];
  };
  // 2 s: the arm straightens from the sag's 6.7 cm no harder than half a g (physics grasp, helper
  // S), at about 8.5 1/s: ~e^-17 of the extension left (it took 1 s at the preset's 16.7 1/s).
  const std::size_t settled = 2000;
  const double e0 = total(settled);
  double worst = 0.0, hold_lo = 1e9, hold_hi = 0.0;
  for (std::size_t f = settled; f + 2 < anim.frames.size(); ++f) {
    worst = std::max(worst, std::abs(total(f) - e0));
    hold_lo = std::min(hold_lo, t.spring_energy[f] + t.kinetic_energy[f]);
    hold_hi = std::max(hold_hi, t.spring_energy[f] + t.kinetic_energy[f]);
  }
  INFO("worst " << worst << " J of a " << swing << " J swing; the hold's energy " << hold_lo << " to " << hold_hi << " J");
  CHECK(worst < 1e-4 * swing);
  CHECK(hold_hi - hold_lo > 0.05 * swing);  // the hold's share really moves
  CHECK(t.damping_loss.back() == 0.0);

  // Damped, the damper's take is what the two lose together.
  const Scene damped = compliant(testing::course({{0, 0, 5}, {1.1, 0, 5}}), 800.0, 0.1, 0.6);
  const SwingResult rd = PhysicsSolver(ps).solve(passive_swing(damped, rig, angle));
  const SwingDiagnostics& dd = rd.diagnostics;
  CHECK(dd.hold_damping_loss > 0.01 * swing);
  CHECK((dd.energy_start + dd.hold_energy_start) - (dd.energy_end + dd.hold_energy_end) ==
        Approx(dd.hold_damping_loss).epsilon(1e-3));
}

TEST_CASE("the hold's energy in every solver's diagnostics, none on rigid holds", "[compliance][energy]") {
  const Scene s = compliant(level_course(), 2000.0);
  for (double w : {0.0, 0.5, 1.0}) {
    CAPTURE(w);
    AnimateOptions opt;
    opt.default_weight = w;
    const Animation anim = animate(s, testing::all_ids(s), BlendSolver{}, opt);
    REQUIRE(complete(anim));
    const double sag = static_sag(*s.handholds[0].compliance, s.gibbon.mass, 9.81);
    // The first swing hangs from its hold since before the clip: at the static sag, at rest.
    CHECK(anim.swings[0].diagnostics.hold_energy_start == Approx(0.5 * 2000.0 * sag * sag).epsilon(1e-6));
    for (const SwingRecord& r : anim.swings) {
      CHECK(r.diagnostics.hold_energy_end > 0.0);
      CHECK(r.diagnostics.hold_damping_loss >= 0.0);
    }
    // The tracks' energies: none before a hold is first grasped, the damper's take never falls.
    for (const HoldTrack& t : hold_tracks(s, anim)) {
      CHECK(t.spring_energy.size() == anim.frames.size());
      for (std::size_t f = 1; f < t.damping_loss.size(); ++f) REQUIRE(t.damping_loss[f] >= t.damping_loss[f - 1]);
    }
    CHECK(hold_tracks(s, anim).back().spring_energy.front() == 0.0);
  }
  const Animation rigid = animate(level_course(), testing::all_ids(level_course()), KeyframeSolver{});
  for (const SwingRecord& r : rigid.swings) {
    CHECK(r.diagnostics.hold_energy_start == 0.0);
    CHECK(r.diagnostics.hold_energy_end == 0.0);
  }
}

TEST_CASE("a mixed course (swing, leap, swing) on 400 N/m holds passes the report", "[compliance][flight]") {
  // The leap's holds are compliant too: the report against the holds' tracks finds the hand on its
  // hold to 1 mm and no pops, for both solvers and the blends, at 30-120 fps. (A ricochetal swing
  // still keeps its locked hold where it was grasped until the release, unloaded: the sag of a
  // hold the gibbon leaps from is not modelled yet, docs/compliance.md.)
  const Scene s = compliant(testing::course({{0, 0, 5}, {1.2, 0, 5}, {3.2, 0, 5}, {4.4, 0.1, 5}}), 400.0);
  for (double fps : {30.0, 60.0, 120.0}) {
    for (double w : {0.0, 0.25, 0.5, 0.75, 1.0}) {
      CAPTURE(fps, w);
      AnimateOptions opt;
      opt.fps = fps;
      opt.default_weight = w;
      opt.default_gait = Gait::Auto;  // the 2 m gap is flown
      const Animation anim = animate(s, testing::all_ids(s), BlendSolver{}, opt);
      REQUIRE(complete(anim));
      REQUIRE(anim.swings[1].diagnostics.flight_time > 0.0);
      const MotionQuality q = quality(s, anim);
      INFO(q.summary());
      CHECK(q.ok());
      CHECK(q.total.locked_hand_error < 1e-3);
    }
  }
}

TEST_CASE("key-based: the start pose hangs from the sagged hold, under it, without a flip", "[compliance][soft]") {
  // The sweep's seed 1: a start hold of 50 N/m sags 1.08 m under the 5.5 kg gibbon, more than a
  // reach. The hang at the start was left where the rigid hold would have it, 0.75 m above the
  // hand on the sagged hold, and the torso flipped over it in the first frames.
  Scene s = testing::course({{0, 0, 10}, {0.78, 0.1, 10.44}, {1.6, 0.1, 10.5}});
  s.handholds[0].compliance = Compliance{50.0, 0.3, 6.4};
  const double sag = s.gibbon.mass * 9.81 / 50.0, reach = s.gibbon.arm_length;
  REQUIRE(sag > reach);
  const Rig rig = make_rig(s.gibbon);
  const SwingState hang = hanging_state(s, rig, 0, Hand::Right, {1, 0, 0});
  CHECK(hang.body.z == Approx(10.0 - sag - reach).margin(1e-12));  // one reach under the sagged hold
  CHECK(hang.hands[static_cast<std::size_t>(Hand::Right)].position.z == Approx(10.0 - sag).margin(1e-12));
  const Animation anim = animate(s, testing::all_ids(s), KeyframeSolver{});
  REQUIRE(complete(anim));
  const RigPose& first = anim.frames[0];
  const Hand locked = other(anim.swings[0].swing.leading);
  CHECK(first.at(hand_joint(locked)).z == Approx(10.0 - sag).margin(1e-9));
  CHECK(first.body().z < first.at(hand_joint(locked)).z - 0.7 * reach);  // hanging under it
  const MotionQuality q = quality(s, anim);
  INFO(q.summary());
  CHECK(q.ok());
  CHECK(q.total.max_joint_step < 0.05);  // the head moved 0.39 m in a frame
  // Rigid, the start is where it always was.
  Scene rigid = s;
  rigid.handholds[0].compliance.reset();
  CHECK(hanging_state(rigid, rig, 0, Hand::Right, {1, 0, 0}).body.z == Approx(10.0 - reach).margin(1e-12));
}

TEST_CASE("key-based: a soft hold whose loading outlasts the swing comes to rest by its end, no pop at the grasp", "[compliance][soft]") {
  // The sweep's seed 38: a hold of 10 N/m (5.75 kg) takes 3.3 s to load; its swing lasts 0.9 s.
  // It sagged on at 1.75 m/s as the swing ended and the body, carried with it, stopped dead at
  // the grasp: a velocity jump of 1.45 m/s.
  Scene s = testing::course({{0, 0, 10}, {1.1, 0, 10}, {1.9, 0.05, 9.1}, {2.9, 0.1, 9.1}});
  const Compliance soft{10.0, 0.35, 5.75};
  s.handholds[1].compliance = soft;
  const double m = s.gibbon.mass;
  for (double fps : {30.0, 60.0, 120.0}) {
    CAPTURE(fps);
    AnimateOptions opt;
    opt.fps = fps;
    const Animation anim = animate(s, testing::all_ids(s), KeyframeSolver{}, opt);
    REQUIRE(complete(anim));
    const SwingRecord& sw = anim.swings[1];
    REQUIRE(load_time(soft, m) > 2.0 * sw.duration);
    const MotionQuality q = quality(s, anim);
    INFO(q.summary());
    CHECK(q.ok());
    CHECK(q.total.boundary_velocity_jump < 0.4);
  }
  // The swing alone, from a hang at the hold's rest place (grasped at rest): the hold ends where
  // the load model has it at the swing's end, at rest there, where the model still sags on.
  Scene at_rest = s;
  at_rest.handholds[1].compliance.reset();
  const Rig rig = make_rig(s.gibbon);
  SwingInput in;
  in.scene = &s;
  in.rig = &rig;
  in.swing = plan_swings(testing::all_ids(s))[1];
  in.incoming = hanging_state(at_rest, rig, 1, other(in.swing.leading), {1, 0, 0});
  in.sample_rate = 1000.0;
  const SwingResult r = KeyframeSolver{}.solve(in);
  REQUIRE(r.diagnostics.reached);
  REQUIRE(r.locked_hold.size() == r.poses.size() + 1);
  const HoldState model = loaded(soft, m, 9.81, {}, r.duration);
  CHECK(model.x > 0.5);  // over half a metre of sag in the swing
  CHECK(model.v > 1.0);  // and still sagging at over a metre a second
  CHECK(r.locked_hold.back() == Approx(model.x).margin(1e-9));
  const std::size_t n = r.locked_hold.size();
  const double h = r.duration - r.times.back();
  CHECK(std::abs(r.locked_hold[n - 1] - r.locked_hold[n - 2]) / h < 0.01);  // at rest at the end
  CHECK(std::abs(r.locked_hold[1] - r.locked_hold[0]) / (r.times[1] - r.times[0]) < 0.01);  // and at the grasp
  double fastest = 0.0;
  for (std::size_t i = 1; i + 1 < r.poses.size(); ++i)
    fastest = std::max(fastest, std::abs(r.locked_hold[i + 1] - r.locked_hold[i]) / (r.times[i + 1] - r.times[i]));
  CHECK(fastest == Approx(1.5 * model.x / r.duration).epsilon(0.01));  // a smoothstep's peak
}

TEST_CASE("key-based: a sag no swing could lift stops the swing, naming the hold, its stiffness and sag", "[compliance][soft]") {
  // 10 N/m sags the start hold 5.4 m: the next hold, 1.49 m away at rest, is out of reach until
  // the branch is lifted 5.2 m, which a swing cannot do (the body at 20 m/s).
  Scene s = testing::course({{0, 0, 10}, {1.49, 0, 10}, {2.5, 0, 10}});
  s.handholds[0].compliance = Compliance{10.0, 0.4, 6.2};
  const Animation anim = animate(s, testing::all_ids(s), KeyframeSolver{});
  REQUIRE(anim.swings.size() == 1);
  CHECK_FALSE(anim.swings[0].diagnostics.reached);
  const std::string& why = anim.swings[0].diagnostics.message;
  CHECK_THAT(why, Catch::Contains("handhold 0 (stiffness 10 N/m, 5.40 m of static sag"));
  CHECK_THAT(why, Catch::Contains("make handhold 0 stiffer (at least"));
  CHECK_THAT(why, Catch::Contains("move handhold 1 closer"));
  // The stiffness it names is enough.
  const auto at = why.find("at least ") + 9;
  const double k = std::stod(why.substr(at));
  CHECK(k > 10.0);
  s.handholds[0].compliance->stiffness = 1.2 * k;
  const Animation stiffer = animate(s, testing::all_ids(s), KeyframeSolver{});
  CHECK(complete(stiffer));
  INFO(quality(s, stiffer).summary());
  CHECK(quality(s, stiffer).ok());
}

TEST_CASE("physics: a hold too stiff or too damped for the step stays finite, one that sinks metres says why", "[compliance][physics][soft]") {
  // The sweep's holds at the edges of the accepted range: 1e9 N/m (a 5e-8 m sag) blew the physics
  // step up (sqrt(k / m) dt of 45: a non-finite pose, every such hold of the compliant sweep); a
  // damping ratio of 10 on a stiff, light hold is taken implicitly.
  const Scene rigid = testing::course({{0, 0, 5}, {1.1, 0, 5.1}, {2.2, 0.1, 5}});
  const Animation ref = animate(rigid, testing::all_ids(rigid), PhysicsSolver{});
  REQUIRE(complete(ref));
  for (const Compliance c : {Compliance{1e9, 0.4, 0.5}, Compliance{1e9, 0.0, 0.001}, Compliance{5000.0, 10.0, 0.05}}) {
    CAPTURE(c.stiffness, c.damping_ratio, c.mass);
    const Scene s = compliant(rigid, c.stiffness, c.damping_ratio, c.mass);
    const Animation anim = animate(s, testing::all_ids(s), PhysicsSolver{});
    REQUIRE(complete(anim));
    const MotionQuality q = quality(s, anim);
    INFO(q.summary());
    CHECK(q.ok());
    if (c.stiffness == 1e9) {
      // Held still where it starts: the rigid animation, but for the 5e-8 m sag of the start.
      REQUIRE(anim.frames.size() == ref.frames.size());
      double worst = 0.0;
      for (std::size_t f = 0; f < anim.frames.size(); ++f)
        worst = std::max(worst, glm::length(anim.frames[f].body() - ref.frames[f].body()));
      CHECK(worst < 1e-5);
    }
  }
  // 10 N/m: the hold, grasped at rest, sank metres under the body and the next hold was out of
  // reach for 95% of the swing; it missed after 11 s of retries. A sag over a reach that leaves
  // the next hold out of reach now stops the swing where it starts, naming the hold, its
  // stiffness and sag, and the stiffness that would do.
  Scene soft = rigid;
  soft.handholds[1].compliance = Compliance{10.0, 0.2, 5.6};
  const Animation anim = animate(soft, testing::all_ids(soft), PhysicsSolver{});
  REQUIRE(anim.swings.size() == 2);
  CHECK(anim.swings[0].diagnostics.reached);
  CHECK_FALSE(anim.swings[1].diagnostics.reached);
  const std::string& why = anim.swings[1].diagnostics.message;
  CHECK_THAT(why, Catch::StartsWith("swing 1: handhold 1 (stiffness 10 N/m, 5.40 m of static sag under the gibbon) sags 5.40 m"));
  CHECK(anim.swings[1].duration == 0.0);
  CHECK_THAT(why, Catch::Contains("beyond two reaches (1.50 m)"));
  CHECK_THAT(why, Catch::Contains("make handhold 1 stiffer (at least"));
  // A miss that is not the hold's says nothing of it.
  Scene firm = rigid;
  firm.handholds[1].compliance = Compliance{2000.0};
  PhysicsSettings weak;
  weak.max_retries = 0;
  weak.body_spring = 0.0;
  weak.guidance = 0.0;
  const Animation missed = animate(firm, testing::all_ids(firm), PhysicsSolver{weak});
  if (!complete(missed)) CHECK_THAT(missed.swings.back().diagnostics.message, !Catch::Contains("sank"));
}
