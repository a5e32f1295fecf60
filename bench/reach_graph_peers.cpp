// Builds the reach graph's edge set two ways on the same sampled points: brachiate's uniform hash
// grid (ReachGraph) and CGAL's Kd_tree with one Fuzzy_sphere range query per handhold, the way a
// CGAL user would write it. Checks that both give the same edges, prints a table with both times
// and the ratio, and writes JSON.
//
//   reach_graph_peers [--scene NX NY NZ CELL REPEATS]... [--seed S] [--max-gap R] [--json FILE]
//
// A scene is sample_scene() on a box of NX x NY x NZ cells of edge CELL metres, corner at 0.
#include <brachiate/brachiate.hpp>

#include <CGAL/Fuzzy_sphere.h>
#include <CGAL/Kd_tree.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/property_map.h>
#include <CGAL/version.h>

#include <boost/iterator/counting_iterator.hpp>
#include <boost/iterator/function_output_iterator.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using PointMap = CGAL::Pointer_property_map<Point>::const_type;
// The tree holds indices into the point array, so a query answers with handhold indices.
using Traits = CGAL::Search_traits_adapter<std::size_t, PointMap, CGAL::Search_traits_3<Kernel>>;
// Default splitter and bucket size; the points cache (last argument) is CGAL's documented speed-up
// for an adapter's tree, 5-7% faster queries here.
using Tree = CGAL::Kd_tree<Traits, CGAL::Sliding_midpoint<Traits>, CGAL::Tag_true, CGAL::Tag_true>;
using Sphere = CGAL::Fuzzy_sphere<Traits>;
using Adjacency = std::vector<std::vector<std::uint32_t>>;

struct SceneSpec {
  int nx = 100, ny = 50, nz = 20;
  double cell = 0.755;
  int repeats = 5;
};

struct Options {
  std::vector<SceneSpec> scenes;
  std::uint64_t seed = 1;
  double max_gap = 0.0;  // 0: 2 x the default arm length
  std::string json;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct CgalTiming {
  double tree = 0.0;     // points copied into CGAL and the tree built
  double queries = 0.0;  // one range query per handhold, answers appended to adjacency lists
};

// Appends a query's answers, the query point excepted. CGAL assigns output iterators, so this is a
// copy-assignable struct rather than a lambda.
struct AppendNeighbour {
  std::vector<std::uint32_t>* out;
  std::size_t self;
  void operator()(std::size_t j) const {
    if (j != self) out->push_back(static_cast<std::uint32_t>(j));
  }
};

// The adjacency lists (each edge in both lists) from CGAL's Kd_tree and Fuzzy_sphere queries.
Adjacency cgal_adjacency(const std::vector<brachiate::Handhold>& holds, double max_gap,
                         CgalTiming& t) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Point> points;
  points.reserve(holds.size());
  for (const auto& h : holds) points.emplace_back(h.position.x, h.position.y, h.position.z);
  const Traits traits(PointMap(points.data()));
  Tree tree(boost::counting_iterator<std::size_t>(0),
            boost::counting_iterator<std::size_t>(points.size()), Tree::Splitter(), traits);
  tree.build();
  t.tree = seconds_since(t0);

  const auto t1 = std::chrono::steady_clock::now();
  Adjacency adj(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    // epsilon 0: exactly the points at most max_gap away (the sphere's boundary included).
    const Sphere query(points[i], max_gap, 0.0, traits);
    tree.search(boost::make_function_output_iterator(AppendNeighbour{&adj[i], i}), query);
  }
  t.queries = seconds_since(t1);
  return adj;
}

// Sorted (id, id) pairs, smaller id first, as ReachGraph::edges() gives them.
std::vector<std::pair<brachiate::HandholdId, brachiate::HandholdId>> edge_list(
    const Adjacency& adj, const std::vector<brachiate::Handhold>& holds) {
  std::vector<std::pair<brachiate::HandholdId, brachiate::HandholdId>> out;
  for (std::size_t i = 0; i < adj.size(); ++i)
    for (std::uint32_t j : adj[i])
      if (holds[i].id < holds[j].id) out.emplace_back(holds[i].id, holds[j].id);
  std::sort(out.begin(), out.end());
  return out;
}

nlohmann::json run_scene(const SceneSpec& spec, const Options& opt) {
  brachiate::SamplingParams p;
  p.box = {brachiate::Vec3{0.0},
           brachiate::Vec3{spec.nx * spec.cell, spec.ny * spec.cell, spec.nz * spec.cell}};
  p.cell_size = spec.cell;
  p.seed = opt.seed;
  const brachiate::Scene scene = brachiate::sample_scene(p);
  const double max_gap = opt.max_gap > 0.0 ? opt.max_gap : 2.0 * scene.gibbon.arm_length;

  std::vector<double> ours, tree, queries, cgal;
  std::size_t our_edges = 0;
  std::vector<std::pair<brachiate::HandholdId, brachiate::HandholdId>> our_edge_list;
  Adjacency cgal_adj;
  for (int r = 0; r < spec.repeats; ++r) {
    {
      const auto t0 = std::chrono::steady_clock::now();
      const brachiate::ReachGraph graph(scene, max_gap);
      ours.push_back(seconds_since(t0));
      our_edges = graph.edge_count();
      if (r + 1 == spec.repeats) our_edge_list = graph.edges();
    }
    CgalTiming t;
    Adjacency adj = cgal_adjacency(scene.handholds, max_gap, t);
    tree.push_back(t.tree);
    queries.push_back(t.queries);
    cgal.push_back(t.tree + t.queries);
    if (r + 1 == spec.repeats) cgal_adj = std::move(adj);
  }

  std::size_t cgal_directed = 0;
  for (const auto& l : cgal_adj) cgal_directed += l.size();
  const std::size_t cgal_edges = cgal_directed / 2;
  const bool same_count = cgal_edges == our_edges && cgal_directed % 2 == 0;
  const bool same_edges = same_count && edge_list(cgal_adj, scene.handholds) == our_edge_list;

  const double n = static_cast<double>(scene.handholds.size());
  nlohmann::json j;
  j["handholds"] = scene.handholds.size();
  j["cells"] = {spec.nx, spec.ny, spec.nz};
  j["cell_size"] = spec.cell;
  j["seed"] = opt.seed;
  j["max_gap"] = max_gap;
  j["repeats"] = spec.repeats;
  j["edges"] = {{"ours", our_edges}, {"cgal", cgal_edges}};
  j["mean_neighbours"] = 2.0 * static_cast<double>(our_edges) / n;
  j["same_edge_count"] = same_count;
  j["same_edge_set"] = same_edges;
  j["median_s"] = {{"ours_hash_grid", median(ours)},
                   {"cgal_tree_build", median(tree)},
                   {"cgal_range_queries", median(queries)},
                   {"cgal_total", median(cgal)}};
  j["all_s"] = {{"ours_hash_grid", ours}, {"cgal_total", cgal}};
  j["ratio_cgal_over_ours"] = median(cgal) / median(ours);
  return j;
}

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "reach_graph_peers: %s\nusage: reach_graph_peers [--scene NX NY NZ CELL REPEATS]... "
               "[--seed S] [--max-gap R] [--json FILE]\n",
               why);
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto need = [&](int k) {
      if (i + k >= argc) usage((a + " needs " + std::to_string(k) + " value(s)").c_str());
    };
    if (a == "--scene") {
      need(5);
      SceneSpec s;
      s.nx = std::atoi(argv[++i]);
      s.ny = std::atoi(argv[++i]);
      s.nz = std::atoi(argv[++i]);
      s.cell = std::atof(argv[++i]);
      s.repeats = std::atoi(argv[++i]);
      if (s.nx < 1 || s.ny < 1 || s.nz < 1 || !(s.cell > 0.0) || s.repeats < 1)
        usage("--scene wants three positive cell counts, a positive cell size and repeats >= 1");
      o.scenes.push_back(s);
    } else if (a == "--seed") {
      need(1);
      o.seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--max-gap") {
      need(1);
      o.max_gap = std::atof(argv[++i]);
    } else if (a == "--json") {
      need(1);
      o.json = argv[++i];
    } else {
      usage(("unknown argument " + a).c_str());
    }
  }
  if (o.scenes.empty()) o.scenes.push_back(SceneSpec{});
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse(argc, argv);
  nlohmann::json results = nlohmann::json::array();
  std::printf("reach graph edge set: brachiate hash grid vs CGAL %s Kd_tree + Fuzzy_sphere "
              "(medians)\n",
              CGAL_VERSION_STR);
  std::printf("%10s %11s %8s %12s %12s %12s %12s %8s %6s\n", "handholds", "edges", "mean nb",
              "ours s", "CGAL tree s", "CGAL query s", "CGAL total s", "ratio", "same");
  bool all_same = true;
  for (const SceneSpec& s : opt.scenes) {
    const nlohmann::json j = run_scene(s, opt);
    const auto& m = j["median_s"];
    std::printf("%10zu %11zu %8.2f %12.4f %12.4f %12.4f %12.4f %7.2fx %6s\n",
                j["handholds"].get<std::size_t>(), j["edges"]["ours"].get<std::size_t>(),
                j["mean_neighbours"].get<double>(), m["ours_hash_grid"].get<double>(),
                m["cgal_tree_build"].get<double>(), m["cgal_range_queries"].get<double>(),
                m["cgal_total"].get<double>(), j["ratio_cgal_over_ours"].get<double>(),
                j["same_edge_set"].get<bool>() ? "yes" : "NO");
    std::fflush(stdout);
    all_same = all_same && j["same_edge_set"].get<bool>();
    results.push_back(j);
  }
  if (!opt.json.empty()) {
    std::ofstream f(opt.json);
    f << results.dump(1) << '\n';
    if (!f) {
      std::fprintf(stderr, "reach_graph_peers: cannot write %s\n", opt.json.c_str());
      return 1;
    }
  }
  if (!all_same) {
    std::fprintf(stderr, "reach_graph_peers: the two edge sets differ\n");
    return 1;
  }
  return 0;
}
