// Walls of a floor plan as line segments, and the test the particle filter needs: does the
// straight move from p to q cross a wall? (issue 10: "particles do not cross walls").
//
// Two segments p→q and a→b cross when each one's end points lie strictly on opposite sides of
// the other's line: orient(a, b, p)·orient(a, b, q) < 0 and orient(p, q, a)·orient(p, q, b) < 0,
// orient(u, v, w) = (v − u) × (w − u) (the sign of the 2-D cross product). Touching or running
// along a wall (a product exactly 0) is not a crossing: a walker may brush a wall, and the
// strict test keeps the answer independent of the order of a wall's end points.
//
// Lookup: a uniform grid of square cells over the walls' bounding box; each cell lists the walls
// whose bounding box overlaps it (built once). A query tests the walls of the cells the move's
// bounding box overlaps, so a step of ~0.7 m tests the handful of walls near it. No allocation
// per query. Coordinates: the local frame of the AP map (m).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace apmap::position {

struct WallSegment {
  double x0_m = 0.0, y0_m = 0.0, x1_m = 0.0, y1_m = 0.0;
};

class WallMap {
 public:
  // cell_m: grid cell side, m, > 0 (2 m: a few steps; finer cells list long walls many times);
  // doubled until the walls' box has at most 2^22 cells. Non-finite or zero-length segments
  // are dropped (counted in dropped()). Throws std::invalid_argument for cell_m ≤ 0 or
  // non-finite, or a wall box whose extent overflows a double.
  explicit WallMap(const std::vector<WallSegment>& walls, double cell_m = 2.0);

  // True when the move from (x0, y0) to (x1, y1) crosses a wall. Never throws; non-finite
  // input is no crossing.
  bool Crosses(double x0_m, double y0_m, double x1_m, double y1_m) const;

  std::size_t size() const { return walls_.size(); }
  std::size_t dropped() const { return dropped_; }
  const std::vector<WallSegment>& walls() const { return walls_; }

 private:
  std::vector<WallSegment> walls_;
  std::size_t dropped_ = 0;
  double x0_m_ = 0.0, y0_m_ = 0.0, cell_m_ = 1.0;
  std::int64_t nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> cell_start_;  // nx·ny + 1 offsets into cell_walls_
  std::vector<std::uint32_t> cell_walls_;
};

// orient(u, v, w) sign test of the header: true when segments p→q and a→b cross properly.
bool SegmentsCross(const WallSegment& move, const WallSegment& wall);

}  // namespace apmap::position
