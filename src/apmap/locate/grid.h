// The search grid of the thesis estimator (§9.3.2): square cells of side res_m over the local
// frame. Cell (i, j) has its centre at (x0_m + i·res_m, y0_m + j·res_m); values are stored row
// by row (index j·nx + i). The default extent is the bounding box of an AP's measurements plus
// a margin (thesis: the local frame; issue 4: bbox + 30 m). The origin is snapped to a multiple
// of res_m so that grids of one AP built at different times share cells (incremental use) and
// translating a scene by a multiple of res_m translates the grid exactly.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "apmap/locate/reading.h"

namespace apmap::locate {

struct GridSpec {
  double x0_m = 0.0;  // centre of cell (0, 0), local frame
  double y0_m = 0.0;
  double res_m = 0.5;  // cell side, m
  int nx = 0;
  int ny = 0;

  std::size_t size() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
  double X(int i) const { return x0_m + res_m * i; }
  double Y(int j) const { return y0_m + res_m * j; }
  double cell_area_m2() const { return res_m * res_m; }
  bool empty() const { return nx <= 0 || ny <= 0; }
};

// Axis-aligned box in the local frame.
struct Box {
  double min_x_m = 0.0, min_y_m = 0.0, max_x_m = 0.0, max_y_m = 0.0;
};

// Bounding box of the measurements' positions (all must be finite; empty span gives a zero box).
Box BoundingBox(std::span<const Reading> readings);

// Grid covering box grown by margin_m on every side, res_m > 0, origin snapped to the res_m
// lattice. Returns an empty spec if the grid would exceed max_cells (caller reports it).
GridSpec MakeGridSpec(const Box& box, double margin_m, double res_m, std::size_t max_cells);

// floor(v_m / cell_m) as an integer key for binning, saturated to ±2^62: a finite coordinate
// too large for long long (the readers accept any finite value) lands in the outermost key
// instead of being undefined behaviour. cell_m > 0.
long long CellKey(double v_m, double cell_m);

// Values on a GridSpec (thesis G; or a log-likelihood), row-major.
struct Grid {
  GridSpec spec;
  std::vector<double> values;
};

}  // namespace apmap::locate
