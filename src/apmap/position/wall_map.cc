#include "apmap/position/wall_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace apmap::position {
namespace {

double Orient(double ux, double uy, double vx, double vy, double wx, double wy) {
  return (vx - ux) * (wy - uy) - (vy - uy) * (wx - ux);
}

}  // namespace

bool SegmentsCross(const WallSegment& m, const WallSegment& w) {
  const double o1 = Orient(w.x0_m, w.y0_m, w.x1_m, w.y1_m, m.x0_m, m.y0_m);
  const double o2 = Orient(w.x0_m, w.y0_m, w.x1_m, w.y1_m, m.x1_m, m.y1_m);
  if (!(o1 * o2 < 0.0)) return false;
  const double o3 = Orient(m.x0_m, m.y0_m, m.x1_m, m.y1_m, w.x0_m, w.y0_m);
  const double o4 = Orient(m.x0_m, m.y0_m, m.x1_m, m.y1_m, w.x1_m, w.y1_m);
  return o3 * o4 < 0.0;
}

WallMap::WallMap(const std::vector<WallSegment>& walls, double cell_m) : cell_m_(cell_m) {
  if (!(cell_m > 0.0) || !std::isfinite(cell_m)) {
    throw std::invalid_argument("WallMap: cell_m must be finite and > 0");
  }
  double x1 = -std::numeric_limits<double>::infinity(), y1 = x1;
  x0_m_ = std::numeric_limits<double>::infinity();
  y0_m_ = x0_m_;
  for (const WallSegment& w : walls) {
    const bool finite = std::isfinite(w.x0_m + w.y0_m + w.x1_m + w.y1_m);
    if (!finite || (w.x0_m == w.x1_m && w.y0_m == w.y1_m)) {
      ++dropped_;
      continue;
    }
    walls_.push_back(w);
    x0_m_ = std::min({x0_m_, w.x0_m, w.x1_m});
    y0_m_ = std::min({y0_m_, w.y0_m, w.y1_m});
    x1 = std::max({x1, w.x0_m, w.x1_m});
    y1 = std::max({y1, w.y0_m, w.y1_m});
  }
  if (walls_.empty()) return;
  if (!std::isfinite(x1 - x0_m_) || !std::isfinite(y1 - y0_m_)) {
    throw std::invalid_argument("WallMap: the walls' extent overflows");
  }
  // A plan far larger than a building: coarser cells (more walls per cell, same answers).
  double cells_x = 0.0, cells_y = 0.0;
  while (true) {
    cells_x = std::floor((x1 - x0_m_) / cell_m_) + 1.0;
    cells_y = std::floor((y1 - y0_m_) / cell_m_) + 1.0;
    if (cells_x * cells_y <= static_cast<double>(1 << 22)) break;
    cell_m_ *= 2.0;
  }
  const double cell_m_used = cell_m_;
  nx_ = static_cast<std::int64_t>(cells_x);
  ny_ = static_cast<std::int64_t>(cells_y);
  const auto cell_of = [&](double v, double origin, std::int64_t n) {
    return std::clamp(static_cast<std::int64_t>(std::floor((v - origin) / cell_m_used)),
                      std::int64_t{0}, n - 1);
  };
  // Two passes (count, then fill): compressed rows, allocated once.
  std::vector<std::uint32_t> count(static_cast<std::size_t>(nx_ * ny_) + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {
      cell_start_.assign(count.size(), 0);
      for (std::size_t c = 0; c + 1 < count.size(); ++c) {
        cell_start_[c + 1] = cell_start_[c] + count[c];
      }
      cell_walls_.resize(cell_start_.back());
      std::fill(count.begin(), count.end(), 0);
    }
    for (std::size_t k = 0; k < walls_.size(); ++k) {
      const WallSegment& w = walls_[k];
      const std::int64_t i0 = cell_of(std::min(w.x0_m, w.x1_m), x0_m_, nx_);
      const std::int64_t i1 = cell_of(std::max(w.x0_m, w.x1_m), x0_m_, nx_);
      const std::int64_t j0 = cell_of(std::min(w.y0_m, w.y1_m), y0_m_, ny_);
      const std::int64_t j1 = cell_of(std::max(w.y0_m, w.y1_m), y0_m_, ny_);
      for (std::int64_t j = j0; j <= j1; ++j) {
        for (std::int64_t i = i0; i <= i1; ++i) {
          const auto c = static_cast<std::size_t>(j * nx_ + i);
          if (pass == 1) cell_walls_[cell_start_[c] + count[c]] = static_cast<std::uint32_t>(k);
          ++count[c];
        }
      }
    }
  }
}

bool WallMap::Crosses(double x0_m, double y0_m, double x1_m, double y1_m) const {
  if (walls_.empty() || !std::isfinite(x0_m + y0_m + x1_m + y1_m)) return false;
  const double lo_x = (std::min(x0_m, x1_m) - x0_m_) / cell_m_;
  const double hi_x = (std::max(x0_m, x1_m) - x0_m_) / cell_m_;
  const double lo_y = (std::min(y0_m, y1_m) - y0_m_) / cell_m_;
  const double hi_y = (std::max(y0_m, y1_m) - y0_m_) / cell_m_;
  const auto nx = static_cast<double>(nx_), ny = static_cast<double>(ny_);
  if (hi_x < 0.0 || hi_y < 0.0 || lo_x >= nx || lo_y >= ny) return false;  // beyond all walls
  const auto i0 = static_cast<std::int64_t>(std::max(0.0, std::floor(lo_x)));
  const auto i1 = static_cast<std::int64_t>(std::min(nx - 1.0, std::floor(hi_x)));
  const auto j0 = static_cast<std::int64_t>(std::max(0.0, std::floor(lo_y)));
  const auto j1 = static_cast<std::int64_t>(std::min(ny - 1.0, std::floor(hi_y)));
  const WallSegment move{x0_m, y0_m, x1_m, y1_m};
  for (std::int64_t j = j0; j <= j1; ++j) {
    for (std::int64_t i = i0; i <= i1; ++i) {
      const auto c = static_cast<std::size_t>(j * nx_ + i);
      for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
        if (SegmentsCross(move, walls_[cell_walls_[k]])) return true;
      }
    }
  }
  return false;
}

}  // namespace apmap::position
