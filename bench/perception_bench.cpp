// Perception on a 640x480 cloud, stage by stage and end to end, beside PCL's tutorial pipeline
// (cylinder_segmentation.rst: PassThrough, NormalEstimation, SACSegmentationFromNormals for the
// plane and then a cylinder) on the same cloud, at 1 and 2 threads. The cloud is the real mug
// scene when PRIMGRASP_DATA is set, else a rendered bottle, can and ball. Counters: radius of
// the best cylinder found (m) and peak memory (VmHWM, MB).
#include <benchmark/benchmark.h>
#include <pcl/ModelCoefficients.h>
#include <pcl/features/normal_3d.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/passthrough.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <primgrasp/camera/look_at.hpp>
#include <primgrasp/camera/render.hpp>
#include <primgrasp/perception/perception.hpp>
#include <primgrasp/perception/shape_extraction.hpp>
#include <string>

#include "clusters.hpp"
#include "normals.hpp"
#include "object_points.hpp"
#include "table_plane.hpp"

namespace pp = primgrasp::perception;

namespace {

double peak_memory_mb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;  // kB
  }
  return 0.0;
}

pp::Cloud rendered_scene() {
  using namespace primgrasp;
  Scene scene;
  scene.table = Table{};
  Object bottle;
  bottle.name = "bottle";
  bottle.primitives = {
      Cylinder{Eigen::Vector3d(0, 0, 0.075), Eigen::Vector3d::UnitZ(), 0.035, 0.15},
      Sphere{Eigen::Vector3d(0, 0, 0.17), 0.03}};
  Object can;
  can.name = "can";
  can.primitives = {
      Cylinder{Eigen::Vector3d(0.12, 0.05, 0.06), Eigen::Vector3d::UnitZ(), 0.04, 0.12}};
  Object ball;
  ball.name = "ball";
  ball.primitives = {Sphere{Eigen::Vector3d(-0.12, 0.04, 0.05), 0.05}};
  scene.objects = {bottle, can, ball};
  RenderRequest request;
  const Eigen::Vector3d target(0, 0, 0.06);
  const double elevation = 35.0 * M_PI / 180.0;
  request.T_scene_camera =
      look_at(target + 0.8 * Eigen::Vector3d(0, -std::cos(elevation), std::sin(elevation)), target);
  return render(scene, request).cloud;
}

const pp::Cloud& bench_cloud() {
  static const pp::Cloud cloud = [] {
    if (const char* data = std::getenv("PRIMGRASP_DATA")) {
      const auto file =
          std::filesystem::path(data) / "real" / "table_scene_mug_stereo_textured.pcd";
      if (std::filesystem::exists(file)) return pp::load_cloud(file);
    }
    return rendered_scene();
  }();
  return cloud;
}

std::vector<int> valid_indices(const pp::Cloud& cloud) {
  std::vector<int> valid;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (pcl::isFinite(cloud[i])) valid.push_back(static_cast<int>(i));
  }
  return valid;
}

pp::PerceptionRequest request_for(const benchmark::State& state) {
  pp::PerceptionRequest request;
  request.threads = static_cast<int>(state.range(0));
  return request;
}

void finish(benchmark::State& state, double radius) {
  state.counters["radius_m"] = radius;
  state.counters["peak_MB"] = peak_memory_mb();
}

double best_cylinder_radius(const pp::PerceptionResult& result) {
  for (const auto& object : result.objects) {
    for (const auto& detected : object.primitives) {
      if (const auto* c = std::get_if<primgrasp::Cylinder>(&detected.primitive)) return c->radius;
    }
  }
  return 0.0;
}

void BM_Extract(benchmark::State& state) {
  const auto& cloud = bench_cloud();
  const auto request = request_for(state);
  pp::PerceptionResult result;
  for (auto _ : state) {
    result = pp::extract(cloud, request);
    benchmark::DoNotOptimize(result);
  }
  state.counters["objects"] = static_cast<double>(result.objects.size());
  finish(state, best_cylinder_radius(result));
}

void BM_Stage1_2_TablePlane(benchmark::State& state) {
  const auto& cloud = bench_cloud();
  const auto valid = valid_indices(cloud);
  const auto request = request_for(state);
  const Eigen::Vector3d viewpoint = cloud.sensor_origin_.head<3>().cast<double>();
  for (auto _ : state) {
    auto table = pp::detect_table(cloud, valid, request, viewpoint);
    benchmark::DoNotOptimize(table);
  }
  finish(state, 0.0);
}

struct Prepared {
  std::vector<int> valid;
  pp::TableDetection table;
  std::vector<int> above;
  std::vector<std::vector<int>> clusters;
};

const Prepared& prepared() {
  static const Prepared p = [] {
    Prepared out;
    const auto& cloud = bench_cloud();
    out.valid = valid_indices(cloud);
    pp::PerceptionRequest request;
    out.table = pp::detect_table(cloud, out.valid, request, Eigen::Vector3d::Zero());
    out.above = pp::points_above_table(cloud, out.valid, out.table, request.prism_min_height,
                                       request.prism_max_height);
    out.clusters = pp::euclidean_clusters(cloud, out.above, request.cluster_tolerance,
                                          request.min_cluster_size, request.max_cluster_size);
    return out;
  }();
  return p;
}

void BM_Stage3_ObjectPoints(benchmark::State& state) {
  const auto& p = prepared();
  for (auto _ : state) {
    auto above = pp::points_above_table(bench_cloud(), p.valid, p.table, 0.01, 0.5);
    benchmark::DoNotOptimize(above);
  }
  state.counters["points"] = static_cast<double>(p.above.size());
  finish(state, 0.0);
}

void BM_Stage4_Clusters(benchmark::State& state) {
  const auto& p = prepared();
  for (auto _ : state) {
    auto clusters = pp::euclidean_clusters(bench_cloud(), p.above, 0.01, 50, 1000000);
    benchmark::DoNotOptimize(clusters);
  }
  state.counters["clusters"] = static_cast<double>(p.clusters.size());
  finish(state, 0.0);
}

pp::Cloud cluster_cloud(const Prepared& p) {
  pp::Cloud points;
  for (const auto& cluster : p.clusters) {
    for (int index : cluster) points.push_back(bench_cloud()[static_cast<std::size_t>(index)]);
  }
  return points;
}

void BM_Stage5_ObjectNormals(benchmark::State& state) {
  const auto points = cluster_cloud(prepared());
  for (auto _ : state) {
    auto normals =
        pp::estimate_normals(points, 25, Eigen::Vector3d::Zero(), static_cast<int>(state.range(0)));
    benchmark::DoNotOptimize(normals);
  }
  state.counters["points"] = static_cast<double>(points.size());
  finish(state, 0.0);
}

void BM_Stage6_Shapes(benchmark::State& state) {
  const auto& p = prepared();
  std::vector<pp::OrientedPoints> clusters;
  for (const auto& cluster : p.clusters) {
    pp::Cloud points;
    for (int index : cluster) points.push_back(bench_cloud()[static_cast<std::size_t>(index)]);
    const auto normals = pp::estimate_normals(points, 25, Eigen::Vector3d::Zero(), 1);
    pp::OrientedPoints oriented;
    for (std::size_t i = 0; i < points.size(); ++i) {
      oriented.points.push_back(points[i].getVector3fMap().cast<double>());
      oriented.normals.push_back(normals[i].getNormalVector3fMap().cast<double>());
    }
    clusters.push_back(std::move(oriented));
  }
  const pp::PerceptionRequest request;
  for (auto _ : state) {  // one thread: clusters run in parallel only in extract()
    std::mt19937_64 rng(1);
    for (const auto& cluster : clusters) {
      auto shapes = pp::extract_shapes(cluster, request, rng);
      benchmark::DoNotOptimize(shapes);
    }
  }
  finish(state, 0.0);
}

// PCL's cylinder-segmentation tutorial, with its settings, on the same cloud.
void BM_Baseline_PclTutorial(benchmark::State& state) {
  using Point = pcl::PointXYZ;
  const auto cloud = std::make_shared<pp::Cloud>(bench_cloud());
  const int threads = static_cast<int>(state.range(0));
  double radius = 0.0;
  for (auto _ : state) {
    auto filtered = std::make_shared<pp::Cloud>();
    pcl::PassThrough<Point> pass;
    pass.setInputCloud(cloud);
    pass.setFilterFieldName("z");
    pass.setFilterLimits(0, 1.5);
    pass.filter(*filtered);
    auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
    auto tree = std::make_shared<pcl::search::KdTree<Point>>();
    if (threads > 1) {
      pcl::NormalEstimationOMP<Point, pcl::Normal> ne(static_cast<unsigned>(threads));
      ne.setSearchMethod(tree);
      ne.setInputCloud(filtered);
      ne.setKSearch(50);
      ne.compute(*normals);
    } else {
      pcl::NormalEstimation<Point, pcl::Normal> ne;
      ne.setSearchMethod(tree);
      ne.setInputCloud(filtered);
      ne.setKSearch(50);
      ne.compute(*normals);
    }
    pcl::SACSegmentationFromNormals<Point, pcl::Normal> seg;
    auto plane_inliers = std::make_shared<pcl::PointIndices>();
    pcl::ModelCoefficients plane;
    seg.setOptimizeCoefficients(true);
    seg.setModelType(pcl::SACMODEL_NORMAL_PLANE);
    seg.setNormalDistanceWeight(0.1);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setMaxIterations(100);
    seg.setDistanceThreshold(0.03);
    seg.setInputCloud(filtered);
    seg.setInputNormals(normals);
    seg.segment(*plane_inliers, plane);
    auto rest = std::make_shared<pp::Cloud>();
    auto rest_normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
    pcl::ExtractIndices<Point> extract;
    extract.setInputCloud(filtered);
    extract.setIndices(plane_inliers);
    extract.setNegative(true);
    extract.filter(*rest);
    pcl::ExtractIndices<pcl::Normal> extract_normals;
    extract_normals.setInputCloud(normals);
    extract_normals.setIndices(plane_inliers);
    extract_normals.setNegative(true);
    extract_normals.filter(*rest_normals);
    pcl::PointIndices cylinder_inliers;
    pcl::ModelCoefficients cylinder;
    seg.setModelType(pcl::SACMODEL_CYLINDER);
    seg.setNormalDistanceWeight(0.1);
    seg.setMaxIterations(10000);
    seg.setDistanceThreshold(0.05);
    seg.setRadiusLimits(0, 0.1);
    seg.setInputCloud(rest);
    seg.setInputNormals(rest_normals);
    seg.segment(cylinder_inliers, cylinder);
    if (cylinder.values.size() == 7) radius = cylinder.values[6];
  }
  finish(state, radius);
}

}  // namespace

BENCHMARK(BM_Stage1_2_TablePlane)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Stage3_ObjectPoints)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Stage4_Clusters)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Stage5_ObjectNormals)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Stage6_Shapes)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Extract)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Baseline_PclTutorial)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(2);

BENCHMARK_MAIN();
