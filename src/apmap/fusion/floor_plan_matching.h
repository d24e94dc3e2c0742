// Dead reckoning matched to a floor plan (`apmap track --floor-map`: a survey without
// waypoints): the walk's steps run through the particle filter (position/particle_filter.h)
// from the track's known start with the plan's walls and no AP map — PDR + walls, map matching
// in the sense of Woodman & Harle 2008 — and the navigator's step points and WiFi measurements
// are moved to the filter's positions at their times.
//
// Why: an AP map is only as good as the places its readings were taken. A dead-reckoned walk
// drifts (heading, step scale) in a way a corridor does not allow; the filter keeps the
// hypotheses that stay inside the walls. On the 18 MS ILC walks the known-start filter with
// walls and WiFi all but off (β = 0.001) scores 2.42 / 4.73 m (median / p90) where dead
// reckoning alone scores 3.17 / 11.87 m (docs/position.md), so the long tail of the survey's
// places shrinks most — exactly what biases the APs near a drifted stretch.
//
// e_m of a moved point: the filter's r95 as the mean distance error that e(t, d) is (thesis
// §8.4): for a 2-D Gaussian the mean radial error is 1.25 σ and the 95 % radius 2.448 σ, so
// e = r95 · 1.25 / 2.448.
#pragma once

#include <span>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/fusion/recorded_walk_fusion.h"
#include "apmap/nav/pedestrian_tracker.h"

namespace apmap::fusion {

// The filter's trajectory of a walk (one point at t_start_s, one after every step), PDR +
// walls from the known start: steps are the navigator's, replayed from start's position and
// heading (nav::ReplayResult::steps, t_start_s its trajectory's first time), so the replay
// that dead-reckoned the walk is the one the filter follows. The same points as the walk
// through FuseRecordedWalk with a map of no AP (every scan skipped). Throws
// std::invalid_argument for invalid settings.
std::vector<position::FusedPoint> MatchToFloorPlan(
    std::span<const nav::TrajectoryPoint> steps, double t_start_s, const position::WallMap& walls,
    const FusionStart& start, const position::ParticleFilterSettings& settings = {});

// Moves every step point and measurement to the trajectory's position at its time (linear
// between the points around it; the first / last point outside the trajectory's span), with
// error_m / e_m from the trajectory's r95. Times in the trajectory's clock. An empty trajectory
// changes nothing.
void MoveToTrajectory(const std::vector<position::FusedPoint>& trajectory,
                      std::vector<nav::TrajectoryPoint>& steps,
                      std::vector<Measurement>& measurements);

}  // namespace apmap::fusion
