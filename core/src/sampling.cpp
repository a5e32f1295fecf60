#include <brachiate/error.hpp>
#include <brachiate/sampling.hpp>

#include <cmath>
#include <string>

namespace brachiate {
namespace {

// SplitMix64: fixed integer arithmetic, so a seed gives the same scene with every compiler and
// standard library (std::uniform_real_distribution is not specified bit for bit).
std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double unit(std::uint64_t& state) {  // [0, 1)
  return static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53;
}

void require(bool ok, const std::string& what) {
  if (!ok) throw InvalidArgument("sampling: " + what);
}

}  // namespace

CellGrid cell_grid(const SamplingParams& p) {
  for (int k = 0; k < 3; ++k) {
    require(std::isfinite(p.box.min[k]) && std::isfinite(p.box.max[k]),
            "the box corners must be finite numbers");
    require(p.box.min[k] < p.box.max[k],
            "box.min[" + std::to_string(k) + "] must be below box.max[" + std::to_string(k) + "]");
  }
  require(std::isfinite(p.cell_size) && p.cell_size > 0.0,
          "cell_size is " + std::to_string(p.cell_size) + "; it must be a positive length in metres");
  require(p.empty_probability >= 0.0 && p.empty_probability < 1.0,
          "empty_probability is " + std::to_string(p.empty_probability) + "; it must be in [0, 1)");
  require(p.jitter >= 0.0 && p.jitter <= 1.0,
          "jitter is " + std::to_string(p.jitter) + "; it must be in [0, 1]");
  require(std::isfinite(p.handhold_radius) && p.handhold_radius > 0.0 && p.handhold_radius <= 1.0,
          "handhold_radius must be in (0, 1] m");
  CellGrid g;
  int n[3];
  double total = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double extent = p.box.max[k] - p.box.min[k];
    const double cells = std::max(1.0, std::round(extent / p.cell_size));
    total *= cells;
    require(total <= 5e7, "the box holds more than 5e7 cells; raise cell_size or shrink the box");
    n[k] = static_cast<int>(cells);
    g.cell[k] = extent / cells;
  }
  require(total >= 2.0, "the box holds a single cell; a scene needs at least two (start and goal)");
  g.nx = n[0];
  g.ny = n[1];
  g.nz = n[2];
  return g;
}

Scene sample_scene(const SamplingParams& p, const GibbonParams& gibbon) {
  const CellGrid g = cell_grid(p);
  Scene s;
  s.gibbon = gibbon;
  s.world.bounds = p.box;
  const std::size_t cells = static_cast<std::size_t>(g.nx) * g.ny * g.nz;
  s.handholds.reserve(static_cast<std::size_t>(static_cast<double>(cells) * (1.0 - p.empty_probability) + 16));
  std::size_t c = 0;
  for (int iz = 0; iz < g.nz; ++iz)
    for (int iy = 0; iy < g.ny; ++iy)
      for (int ix = 0; ix < g.nx; ++ix, ++c) {
        // One stream per cell, keyed by the seed and the cell index.
        std::uint64_t state = p.seed * 0xD1B54A32D192ED03ull + c * 0x8CB92BA72F3D8DD7ull;
        splitmix64(state);
        const bool first = c == 0, last = c + 1 == cells;
        const double u = unit(state);
        if (!first && !last && u < p.empty_probability) continue;
        Handhold h;
        h.id = static_cast<HandholdId>(s.handholds.size());
        h.radius = p.handhold_radius;
        if (first) {
          h.position = p.box.min;
        } else if (last) {
          h.position = p.box.max;
        } else {
          const int idx[3] = {ix, iy, iz};
          for (int k = 0; k < 3; ++k) {
            const double centre = p.box.min[k] + (idx[k] + 0.5) * g.cell[k];
            h.position[k] = centre + p.jitter * 0.5 * g.cell[k] * (2.0 * unit(state) - 1.0);
          }
        }
        s.handholds.push_back(h);
      }
  s.start = s.handholds.front().id;
  s.goal = s.handholds.back().id;
  return s;
}

}  // namespace brachiate
