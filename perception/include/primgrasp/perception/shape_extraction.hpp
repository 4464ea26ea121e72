#pragma once
/// Shape search in one cluster (docs/design.md 3.5, thesis Algorithm 4.1): candidates from minimal
/// sets of every enabled type, the best one (simpler types preferred), accepted when it
/// explains more than th2 of the cluster, its points removed, until fewer than th1 remain.
#include <Eigen/Core>
#include <primgrasp/perception/perception_request.hpp>
#include <primgrasp/perception/shape_model.hpp>
#include <random>
#include <vector>

namespace primgrasp::perception {

/// Points with unit normals (the same length); a NaN normal marks a point without one.
struct OrientedPoints {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;
};

struct ExtractedShape {
  ShapeModel model;          ///< refined when request.refine
  std::vector<int> inliers;  ///< indices into the OrientedPoints, each in one shape only
};

/// The shapes of one cluster in the order found. Deterministic for a given rng state.
std::vector<ExtractedShape> extract_shapes(const OrientedPoints& cluster,
                                           const PerceptionRequest& request, std::mt19937_64& rng);

/// The indices among `candidates` that support `model` (thesis 4.2.1).
std::vector<int> supporting_points(const ShapeModel& model, const OrientedPoints& cloud,
                                   const std::vector<int>& candidates, double inlier_distance,
                                   double alpha);

}  // namespace primgrasp::perception
