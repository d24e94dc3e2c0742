#include "apmap/locate/field_method.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "apmap/locate/baselines.h"
#include "apmap/locate/geometric_median.h"

namespace apmap::locate {
namespace {

// The position error of the readings that place the AP: the median e of the 10 strongest.
// A walk's dead-reckoning error is mostly a coherent drift (heading, scale), so the AP placed
// from its readings moves with them rather than averaging it away.
double ReadingError(std::span<const Reading> measurements) {
  std::vector<double> e;
  for (const Reading& m : StrongestReadings(measurements, 10)) e.push_back(m.e_m);
  if (e.empty()) return 0.0;
  std::nth_element(e.begin(), e.begin() + static_cast<std::ptrdiff_t>(e.size() / 2), e.end());
  return e[e.size() / 2];
}

// How far the strongest reading says the AP can be: the distance at which the log-distance law
// with C (the site prior, else kNominalC1mDbm) and n = 2.5 gives that RSSI. Without a fit the
// readings' spread says nothing about the AP's distance from them (one place: spread 0).
double RangeOfStrongest(std::span<const Reading> measurements, double c_dbm) {
  double strongest = -std::numeric_limits<double>::infinity();
  for (const Reading& m : measurements) strongest = std::max(strongest, m.rssi_dbm);
  const double c = std::isfinite(c_dbm) ? c_dbm : kNominalC1mDbm;
  return std::pow(10.0, (c - strongest) / (10.0 * kNominalN));
}

FieldMethodResult CentroidFallback(std::span<const Reading> measurements, double c_dbm,
                                   std::string why) {
  FieldMethodResult r;
  const PointEstimate c = TopWeightedCentroid(measurements, 10);
  if (!c.ok) return r;
  std::vector<Point2> places;
  for (const Reading& m : StrongestReadings(measurements, 10)) places.push_back({m.x_m, m.y_m});
  const double spread = MaxDistance(places, {c.x_m, c.y_m});
  r.ok = true;
  r.fallback = true;
  r.x_m = c.x_m;
  r.y_m = c.y_m;
  const double r_e = kReadingError95 * ReadingError(measurements);
  r.r95_m = std::sqrt(kVoteSpreadTo95 * kVoteSpreadTo95 * spread * spread +
                      kHeightBlur95M * kHeightBlur95M + r_e * r_e);
  r.r95_m = std::max(r.r95_m, RangeOfStrongest(measurements, c_dbm));
  r.area95_m2 = M_PI * r.r95_m * r.r95_m;
  r.c_dbm = r.n = std::numeric_limits<double>::quiet_NaN();
  r.note = std::move(why) + ": centroid of the 10 strongest readings";
  return r;
}

}  // namespace

LineDegeneracy LineDegeneracyRadius(std::span<const Point2> places, double x_m, double y_m,
                                    double height_m) {
  LineDegeneracy out;
  const double h2 = height_m * height_m;
  double w_sum = 0.0, mx = 0.0, my = 0.0;
  std::vector<double> w(places.size());
  for (std::size_t i = 0; i < places.size(); ++i) {
    const double r2 = (places[i].x_m - x_m) * (places[i].x_m - x_m) +
                      (places[i].y_m - y_m) * (places[i].y_m - y_m) + std::max(h2, 1e-6);
    w[i] = 1.0 / (r2 * r2);
    w_sum += w[i];
    mx += w[i] * places[i].x_m;
    my += w[i] * places[i].y_m;
  }
  if (places.size() < 2 || !(w_sum > 0.0)) return out;
  mx /= w_sum;
  my /= w_sum;
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < places.size(); ++i) {
    const double dx = places[i].x_m - mx, dy = places[i].y_m - my;
    sxx += w[i] * dx * dx;
    sxy += w[i] * dx * dy;
    syy += w[i] * dy * dy;
  }
  sxx /= w_sum;
  sxy /= w_sum;
  syy /= w_sum;
  // The smaller eigenvalue of [[sxx, sxy], [sxy, syy]] and its eigenvector (the minor axis).
  const double half_trace = 0.5 * (sxx + syy);
  const double root = std::hypot(0.5 * (sxx - syy), sxy);
  const double lambda_min = std::max(0.0, half_trace - root);
  double ux = sxy, uy = lambda_min - sxx;  // (A − λI)u = 0, first row
  if (std::hypot(ux, uy) < 1e-12) {
    ux = lambda_min - syy;
    uy = sxy;
  }
  if (std::hypot(ux, uy) < 1e-12) {  // isotropic: any axis
    ux = 0.0;
    uy = 1.0;
  }
  const double norm = std::hypot(ux, uy);
  ux /= norm;
  uy /= norm;
  out.perpendicular_spread_m = std::sqrt(lambda_min);
  out.offset_m = (x_m - mx) * ux + (y_m - my) * uy;
  out.distance_m = std::sqrt(out.offset_m * out.offset_m + h2);
  const double mismatch = 2.0 * out.perpendicular_spread_m / std::max(out.distance_m, 1e-9);
  out.collinearity = 1.0 / (1.0 + mismatch * mismatch);
  out.r95_m = std::sqrt(out.collinearity) * (std::abs(out.offset_m) + out.distance_m);
  return out;
}

FieldMethodResult LocateFieldMethod(std::span<const Measurement> measurements,
                                    const FieldSettings& field, const JointSettings& joint,
                                    std::span<const MissPoint> misses) {
  return LocateFieldMethod(ToReadings(measurements), field, joint, misses);
}

FieldMethodResult LocateFieldMethod(std::span<const Reading> measurements,
                                    const FieldSettings& field, const JointSettings& joint,
                                    std::span<const MissPoint> misses) {
  if (measurements.empty()) return {};
  const FieldEstimate f =
      EstimateField(measurements, field, joint.c_prior_dbm, joint.c_prior_std_db);
  if (!f.ok) {
    return CentroidFallback(measurements, joint.c_prior_dbm, "too few distinct positions");
  }
  std::vector<Point2> votes{{f.x_m, f.y_m}};
  std::string note = "votes: field";
  const JointGroup group{measurements, misses, joint.c_prior_dbm, joint.c_prior_std_db};
  // Only its position votes: no uncertainty terms, and (as the site prior's first pass) a 4×
  // coarser profile grid, the Ceres refinement recovering the resolution.
  JointSettings vote = joint;
  vote.model_error = false;
  vote.jackknife_sectors = 0;
  vote.res_m = 4.0 * joint.res_m;
  const JointEstimate j = EstimateJoint(std::span<const JointGroup>(&group, 1), vote);
  if (j.ok && !j.ill_conditioned) {
    votes.push_back({j.x_m, j.y_m});
    note += ", joint";
  } else {
    const PointEstimate c = TopWeightedCentroid(measurements, 10);
    votes.push_back({c.x_m, c.y_m});
    note += ", centroid10 (joint: " + (j.reason.empty() ? std::string("no fit") : j.reason) + ")";
  }
  votes.push_back({f.peak_x_m, f.peak_y_m});
  note += ", smoothed peak";
  const Point2 g = GeometricMedian(votes);
  FieldMethodResult r;
  r.ok = true;
  r.x_m = g.x_m;
  r.y_m = g.y_m;
  const double spread = MaxDistance(votes, g);
  const double r_fit = PosteriorRadius(f, g.x_m, g.y_m);
  const double r_e = kReadingError95 * ReadingError(measurements);
  std::vector<Point2> places;
  for (const joint::Bin& b : joint::BinMeasurements(measurements, field.bin_m)) {
    places.push_back({b.x, b.y});
  }
  const LineDegeneracy line = LineDegeneracyRadius(places, g.x_m, g.y_m, f.height_m);
  r.r95_m = std::sqrt(r_fit * r_fit + kVoteSpreadTo95 * kVoteSpreadTo95 * spread * spread +
                      kHeightBlur95M * kHeightBlur95M + r_e * r_e + line.r95_m * line.r95_m);
  r.r95_line_m = line.r95_m;
  r.area95_m2 = M_PI * r.r95_m * r.r95_m;
  r.c_dbm = f.c_dbm;
  r.n = f.n;
  r.note = std::move(note);
  return r;
}

}  // namespace apmap::locate
