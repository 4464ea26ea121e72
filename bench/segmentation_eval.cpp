// segmentation_eval: perception's objects scored against labelled clouds (mOSD's scheme:
// 0 invalid, 1-9 the table, label / 10 >= 2 the physical object). Per scene and in total:
// labelled objects found (a reported object with intersection-over-union >= 0.5), merges (a
// reported object holding most of two labelled ones), splits (a labelled object of which two
// reported objects each hold a fifth or more), the best primitive of each found object, and for
// labelled objects whose outer wall fits an upright circle (80 % of its points within 3 mm),
// the error of the found object's radius. Methods: `primgrasp` (perception::extract) and `lccp`
// (PCL's supervoxels + LCCP on the whole cloud with the defaults of PCL's LCCP example, every
// segment of at least 50 points a reported object).
//
//   segmentation_eval [--method primgrasp|lccp] [--threads N] [--param name=value]... CLOUD|DIR...
#include <pcl/common/centroid.h>
#include <pcl/common/point_tests.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_circle.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/perception/perception.hpp>
#include <set>
#include <string>
#include <vector>

#include "convex_segments.hpp"

namespace fs = std::filesystem;
namespace pp = primgrasp::perception;

namespace {

struct Options {
  std::string method = "primgrasp";
  bool verbose = false;  ///< a line per labelled object not found
  pp::PerceptionRequest request;
  std::vector<fs::path> clouds;
};

/// One labelled physical object: its points and, when its side fits an upright circle, the
/// circle's radius.
struct LabelledObject {
  int id = 0;  ///< label / 10
  std::vector<int> indices;
  double radius = 0.0;                 ///< m; 0: not an upright cylinder
  double lowest = 0.0, highest = 0.0;  ///< m above the labelled table
};

/// What a method reports: per object its cloud indices and a short description of its best
/// primitive ("cylinder|" for an upright one, "cylinder-" lying, "box", "plane", ...).
struct Reported {
  std::vector<int> indices;
  std::string type = "-";
  double vertical_radius = 0.0;  ///< m, the radius of its best primitive when an upright cylinder
};

struct SceneScore {
  int labelled = 0, found = 0, reported = 0, merges = 0, splits = 0;
  int upright = 0, upright_found = 0, radius_within_5mm = 0;
  double radius_error_sum = 0.0;
  std::map<std::string, int> types;
  double milliseconds = 0.0;
};

Eigen::Vector3d position(const pp::Cloud& cloud, int index) {
  return cloud[static_cast<std::size_t>(index)].getVector3fMap().cast<double>();
}

// The table plane of the labels (1-9): n . x + d = 0, n towards the camera.
Eigen::Vector4d labelled_table(const pp::Cloud& cloud, const std::vector<std::uint32_t>& labels) {
  pcl::Indices table;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] >= 1 && labels[i] <= 9 && pcl::isFinite(cloud[i])) table.push_back(int(i));
  }
  Eigen::Matrix3f covariance = Eigen::Matrix3f::Zero();
  Eigen::Vector4f centroid = Eigen::Vector4f::Zero();
  pcl::computeMeanAndCovarianceMatrix(cloud, table, covariance, centroid);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> solver(covariance);
  Eigen::Vector3d n = solver.eigenvectors().col(0).cast<double>();
  const Eigen::Vector3d c = centroid.head<3>().cast<double>();
  if (n.dot(cloud.sensor_origin_.head<3>().cast<double>() - c) < 0.0) n = -n;
  return {n.x(), n.y(), n.z(), -n.dot(c)};
}

// Radius of the upright circle through the outer wall: RANSAC on the side points (heights
// 20-80 % of the object), then least squares on the inliers. Not a least-squares fit to all side
// points: near the table the labels hold a tin's bottom bead and, at the silhouette, mixed
// pixels spread 1-2 cm outwards (learn39's big tin: r 0.093 m from 1.5 cm up, 0.100 m with the
// lowest 1.5 cm), and near the top a lid's skirt or an open container's rim; the fingers touch
// the wall. A labelled object counts when at least 80 % of its side points lie within 3 mm of
// the circle and the radius is at most 15 cm (a flat box face fits a circle of 25 cm as well:
// learn7); else 0.
double upright_radius(const pp::Cloud& cloud, const std::vector<int>& indices,
                      const Eigen::Vector4d& table) {
  constexpr double kWallTolerance = 0.003;  // m
  const Eigen::Vector3d n = table.head<3>();
  double top = 0.0;
  for (int i : indices) top = std::max(top, n.dot(position(cloud, i)) + table[3]);
  const Eigen::Vector3d x = n.unitOrthogonal(), y = n.cross(x);
  auto flat = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (int i : indices) {
    const Eigen::Vector3d p = position(cloud, i);
    const double h = n.dot(p) + table[3];
    if (h < 0.2 * top || h > 0.8 * top) continue;
    flat->push_back(pcl::PointXYZ(float(x.dot(p)), float(y.dot(p)), 0.0f));
  }
  if (flat->size() < 30) return 0.0;
  // PCL's model seeds its sampler with a fixed seed: the reference is the same on every run.
  auto model = std::make_shared<pcl::SampleConsensusModelCircle2D<pcl::PointXYZ>>(flat);
  model->setRadiusLimits(0.005, 0.15);
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, kWallTolerance);
  ransac.setMaxIterations(500);
  if (!ransac.computeModel()) return 0.0;
  pcl::Indices inliers;
  ransac.getInliers(inliers);
  Eigen::VectorXf coarse, fitted;
  ransac.getModelCoefficients(coarse);
  model->optimizeModelCoefficients(inliers, coarse, fitted);
  model->selectWithinDistance(fitted, kWallTolerance, inliers);
  const bool wall = 5 * inliers.size() >= 4 * flat->size();
  return wall && fitted[2] > 0.0f && fitted[2] <= 0.15f ? double(fitted[2]) : 0.0;
}

std::vector<LabelledObject> labelled_objects(const pp::Cloud& cloud,
                                             const std::vector<std::uint32_t>& labels,
                                             const Eigen::Vector4d& table) {
  std::map<int, std::vector<int>> members;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] >= 20 && pcl::isFinite(cloud[i])) members[int(labels[i] / 10)].push_back(int(i));
  }
  std::vector<LabelledObject> objects;
  for (auto& [id, indices] : members) {
    LabelledObject object;
    object.id = id;
    object.radius = upright_radius(cloud, indices, table);
    object.lowest = 1e9;
    object.highest = -1e9;
    for (int i : indices) {
      const double h = table.head<3>().dot(position(cloud, i)) + table[3];
      object.lowest = std::min(object.lowest, h);
      object.highest = std::max(object.highest, h);
    }
    object.indices = std::move(indices);
    objects.push_back(std::move(object));
  }
  return objects;
}

std::string describe(const primgrasp::Primitive& primitive, const Eigen::Vector3d& up,
                     double* vertical_radius) {
  if (const auto* c = std::get_if<primgrasp::Cylinder>(&primitive)) {
    const bool upright = std::abs(c->axis.normalized().dot(up)) > std::cos(15.0 * M_PI / 180.0);
    if (upright) *vertical_radius = c->radius;
    return upright ? "cylinder|" : "cylinder-";
  }
  if (std::holds_alternative<primgrasp::Box>(primitive)) return "box";
  if (std::holds_alternative<primgrasp::PlanePatch>(primitive)) return "plane";
  if (std::holds_alternative<primgrasp::Sphere>(primitive)) return "sphere";
  return "cone";
}

std::vector<Reported> run_primgrasp(const pp::Cloud& cloud, const Options& options,
                                    const Eigen::Vector3d& up, pp::StageTimes& times) {
  const pp::PerceptionResult result = pp::extract(cloud, options.request);
  times = result.times;
  std::vector<Reported> reported;
  for (const auto& object : result.objects) {
    Reported r;
    r.indices = object.indices;
    if (!object.primitives.empty())
      r.type = describe(object.primitives[0].primitive, up, &r.vertical_radius);
    reported.push_back(std::move(r));
  }
  return reported;
}

std::vector<Reported> run_lccp(const pp::Cloud& cloud) {
  std::vector<int> finite;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (pcl::isFinite(cloud[i])) finite.push_back(int(i));
  }
  std::vector<Reported> reported;
  for (auto& segment : pp::convex_segments(cloud, finite)) {
    if (segment.size() < 50) continue;
    Reported r;
    r.indices = std::move(segment);
    reported.push_back(std::move(r));
  }
  return reported;
}

std::size_t overlap(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> common;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(common));
  return common.size();
}

SceneScore score(const std::vector<LabelledObject>& labelled, const std::vector<Reported>& reported,
                 bool verbose) {
  SceneScore s;
  s.labelled = int(labelled.size());
  s.reported = int(reported.size());
  std::vector<std::vector<std::size_t>> common(labelled.size(),
                                               std::vector<std::size_t>(reported.size()));
  for (std::size_t l = 0; l < labelled.size(); ++l) {
    for (std::size_t r = 0; r < reported.size(); ++r)
      common[l][r] = overlap(labelled[l].indices, reported[r].indices);
  }
  for (std::size_t l = 0; l < labelled.size(); ++l) {
    const LabelledObject& object = labelled[l];
    if (object.radius > 0.0) ++s.upright;
    int holders = 0;
    for (std::size_t r = 0; r < reported.size(); ++r) {
      if (5 * common[l][r] >= object.indices.size()) ++holders;
      const double iou = double(common[l][r]) /
                         double(object.indices.size() + reported[r].indices.size() - common[l][r]);
      if (iou < 0.5) continue;
      ++s.found;
      ++s.types[reported[r].type];
      if (object.radius > 0.0 && reported[r].vertical_radius > 0.0) {
        const double error = std::abs(reported[r].vertical_radius - object.radius);
        ++s.upright_found;
        s.radius_error_sum += error;
        if (error <= 0.005) ++s.radius_within_5mm;
      }
    }
    if (holders >= 2) ++s.splits;
    if (verbose) {
      std::printf("  object %d: %zu points, r %.4f, %.3f-%.3f m up;", object.id,
                  object.indices.size(), object.radius, object.lowest, object.highest);
      for (std::size_t r = 0; r < reported.size(); ++r) {
        if (20 * common[l][r] < object.indices.size()) continue;
        std::printf(" [%zu: %zu pts, %.0f %% of it, %s", r, reported[r].indices.size(),
                    100.0 * double(common[l][r]) / double(object.indices.size()),
                    reported[r].type.c_str());
        if (reported[r].vertical_radius > 0.0) std::printf(" r %.4f", reported[r].vertical_radius);
        std::printf("]");
      }
      std::printf("\n");
    }
  }
  for (std::size_t r = 0; r < reported.size(); ++r) {
    int most = 0;
    for (std::size_t l = 0; l < labelled.size(); ++l) {
      if (2 * common[l][r] > labelled[l].indices.size()) ++most;
    }
    if (most >= 2) ++s.merges;
  }
  return s;
}

void add(SceneScore& total, const SceneScore& s) {
  total.labelled += s.labelled;
  total.found += s.found;
  total.reported += s.reported;
  total.merges += s.merges;
  total.splits += s.splits;
  total.upright += s.upright;
  total.upright_found += s.upright_found;
  total.radius_within_5mm += s.radius_within_5mm;
  total.radius_error_sum += s.radius_error_sum;
  for (const auto& [type, n] : s.types) total.types[type] += n;
}

std::string types_text(const std::map<std::string, int>& types) {
  std::string text;
  for (const auto& [type, n] : types)
    text += (text.empty() ? "" : " ") + type + ":" + std::to_string(n);
  return text.empty() ? "-" : text;
}

void print_row(const std::string& name, const SceneScore& s) {
  std::printf("%-22s %3d/%-3d %4d %6d %6d  %2d/%-2d %7.1f  %8.1f  %s\n", name.c_str(), s.found,
              s.labelled, s.reported, s.merges, s.splits, s.radius_within_5mm, s.upright,
              s.upright_found ? 1000.0 * s.radius_error_sum / s.upright_found : 0.0, s.milliseconds,
              types_text(s.types).c_str());
}

Options parse(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw primgrasp::InputError(arg + ": needs a value");
      return argv[++i];
    };
    if (arg == "--verbose") {
      options.verbose = true;
    } else if (arg == "--method") {
      options.method = value();
      if (options.method != "primgrasp" && options.method != "lccp")
        throw primgrasp::InputError("--method: primgrasp or lccp, got '" + options.method + "'");
    } else if (arg == "--threads") {
      pp::set_param(options.request, "threads=" + value());
    } else if (arg == "--param") {
      pp::set_param(options.request, value());
    } else if (fs::is_directory(arg)) {
      for (const auto& entry : fs::directory_iterator(arg)) {
        if (entry.path().extension() == ".pcd") options.clouds.push_back(entry.path());
      }
    } else {
      options.clouds.emplace_back(arg);
    }
  }
  // learn2 before learn10: the number in the name, then the name.
  const auto number = [](const fs::path& p) {
    const std::string s = p.stem().string();
    const auto digit = s.find_first_of("0123456789");
    return digit == std::string::npos ? -1 : std::stoi(s.substr(digit));
  };
  std::sort(options.clouds.begin(), options.clouds.end(), [&](const auto& a, const auto& b) {
    return std::make_pair(number(a), a.string()) < std::make_pair(number(b), b.string());
  });
  if (options.clouds.empty()) throw primgrasp::InputError("no labelled cloud given (CLOUD or DIR)");
  return options;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options options = parse(argc, argv);
    std::printf("method %s\n%-22s %7s %4s %6s %6s  %5s %7s  %8s  %s\n", options.method.c_str(),
                "scene", "found", "rep", "merges", "splits", "r<5mm", "|dr|mm", "ms",
                "best primitive of found objects");
    SceneScore total;
    std::vector<double> times;
    pp::StageTimes sums;
    for (const auto& file : options.clouds) {
      pcl::PointCloud<pcl::PointXYZRGBL> labelled_cloud;
      if (pcl::io::loadPCDFile(file.string(), labelled_cloud) != 0)
        throw primgrasp::InputError(file.string() + ": cannot read as a labelled PCD");
      pp::Cloud cloud;
      pcl::copyPointCloud(labelled_cloud, cloud);
      std::vector<std::uint32_t> labels;
      for (const auto& p : labelled_cloud) labels.push_back(p.label);
      const Eigen::Vector4d table = labelled_table(cloud, labels);
      const auto objects = labelled_objects(cloud, labels, table);
      const auto start = std::chrono::steady_clock::now();
      pp::StageTimes stages;
      const auto reported = options.method == "lccp"
                                ? run_lccp(cloud)
                                : run_primgrasp(cloud, options, table.head<3>(), stages);
      sums.table_plane += stages.table_normals + stages.table_plane;
      sums.object_points += stages.object_points;
      sums.clusters += stages.clusters;
      sums.split += stages.split;
      sums.object_normals += stages.object_normals;
      sums.shapes += stages.shapes;
      sums.total += stages.total;
      SceneScore s = score(objects, reported, options.verbose);
      s.milliseconds =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count();
      times.push_back(s.milliseconds);
      print_row(file.stem().string(), s);
      add(total, s);
    }
    std::sort(times.begin(), times.end());
    total.milliseconds = times[times.size() / 2];
    print_row("total (ms: median)", total);
    std::printf(
        "found %.1f %%  merges %.1f %% of reported  splits %d  upright cylinders "
        "within 5 mm %.1f %% (%d/%d)\n",
        100.0 * total.found / std::max(1, total.labelled),
        100.0 * total.merges / std::max(1, total.reported), total.splits,
        100.0 * total.radius_within_5mm / std::max(1, total.upright), total.radius_within_5mm,
        total.upright);
    if (sums.total > 0.0) {
      const double n = double(times.size());
      std::printf(
          "perception: mean %.1f ms per cloud, of which the split of touching objects "
          "%.1f ms (%.0f %%)\n",
          sums.total / n, sums.split / n, 100.0 * sums.split / sums.total);
      std::printf(
          "stages, mean ms: table %.1f, points above it %.1f, clusters %.1f, split %.1f, "
          "normals %.1f, shapes %.1f\n",
          sums.table_plane / n, sums.object_points / n, sums.clusters / n, sums.split / n,
          sums.object_normals / n, sums.shapes / n);
    }
    return 0;
  } catch (const std::invalid_argument& error) {
    std::cerr << "segmentation_eval: " << error.what() << '\n';
    return 2;
  }
}
