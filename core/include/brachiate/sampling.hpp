#pragma once
// Stratified handhold sampling (the paper's section 3): the box is cut into uniform cells and
// every cell holds one jittered handhold, unless it is left empty with `empty_probability`.
#include <brachiate/scene.hpp>

#include <cstdint>

namespace brachiate {

struct SamplingParams {
  Bounds box{Vec3{0.0, 0.0, 3.0}, Vec3{16.0, 5.0, 6.0}};
  // Wanted cell edge, metres. Each axis gets round(extent / cell_size) cells (at least one),
  // stretched to tile the box exactly.
  double cell_size = 0.9;
  double empty_probability = 0.0;  // chance, in [0, 1), that a cell holds no handhold
  // How far a handhold may move from its cell centre, as a fraction of the half cell.
  double jitter = 1.0;
  std::uint64_t seed = 1;
  double handhold_radius = 0.03;
};

struct CellGrid {
  int nx = 1, ny = 1, nz = 1;
  Vec3 cell{1.0};  // actual cell size on each axis
};
CellGrid cell_grid(const SamplingParams& params);  // throws InvalidArgument on bad params

// Handhold ids are 0..n-1 in cell order (x fastest). The start is the hold of the first
// cell, placed exactly at box.min; the goal that of the last cell, at box.max. Those two cells
// are never empty. The same parameters give the same scene on every run and machine.
Scene sample_scene(const SamplingParams& params, const GibbonParams& gibbon = {});

}  // namespace brachiate
