#include <cmath>
#include <functional>
#include <map>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/limits.hpp>
#include <primgrasp/perception/perception_request.hpp>
#include <sstream>

namespace primgrasp::perception {

namespace {

std::string trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t");
  return s.substr(begin, end - begin + 1);
}

double parse_double(const std::string& text, const std::string& where) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(value)) {
    throw InputError(where + ": expected a finite number, got '" + text + "'");
  }
  return value;
}

long long parse_integer(const std::string& text, const std::string& where) {
  std::size_t used = 0;
  long long value = 0;
  try {
    value = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) {
    throw InputError(where + ": expected an integer, got '" + text + "'");
  }
  return value;
}

bool parse_bool(const std::string& text, const std::string& where) {
  if (text == "true" || text == "1" || text == "on" || text == "yes") return true;
  if (text == "false" || text == "0" || text == "off" || text == "no") return false;
  throw InputError(where + ": expected true or false, got '" + text + "'");
}

Eigen::Vector3d parse_vector(const std::string& text, const std::string& where) {
  std::stringstream stream(text);
  std::string item;
  std::vector<double> values;
  while (std::getline(stream, item, ',')) values.push_back(parse_double(trim(item), where));
  if (values.size() != 3) {
    throw InputError(where + ": expected three numbers x,y,z, got '" + text + "'");
  }
  return {values[0], values[1], values[2]};
}

using Setter = std::function<void(PerceptionRequest&, const std::string&, const std::string&)>;

template <typename Field>
Setter number(Field PerceptionRequest::*field) {
  return [field](PerceptionRequest& r, const std::string& v, const std::string& where) {
    if constexpr (std::is_floating_point_v<Field>) {
      r.*field = parse_double(v, where);
    } else if constexpr (std::is_same_v<Field, bool>) {
      r.*field = parse_bool(v, where);
    } else {
      const long long value = parse_integer(v, where);
      if (value < 0 && std::is_unsigned_v<Field>) {
        throw InputError(where + ": must not be negative, got " + v);
      }
      r.*field = static_cast<Field>(value);
    }
  };
}

const std::map<std::string, Setter>& setters() {
  static const std::map<std::string, Setter> table = {
      {"normal_neighbours", number(&PerceptionRequest::normal_neighbours)},
      {"viewpoint", [](PerceptionRequest& r, const std::string& v,
                       const std::string& w) { r.viewpoint = parse_vector(v, w); }},
      {"up", [](PerceptionRequest& r, const std::string& v,
                const std::string& w) { r.up = parse_vector(v, w); }},
      {"plane_angle", number(&PerceptionRequest::plane_angle)},
      {"plane_distance", number(&PerceptionRequest::plane_distance)},
      {"plane_normal_angle", number(&PerceptionRequest::plane_normal_angle)},
      {"plane_iterations", number(&PerceptionRequest::plane_iterations)},
      {"plane_sample_points", number(&PerceptionRequest::plane_sample_points)},
      {"plane_min_fraction", number(&PerceptionRequest::plane_min_fraction)},
      {"prism_min_height", number(&PerceptionRequest::prism_min_height)},
      {"prism_max_height", number(&PerceptionRequest::prism_max_height)},
      {"cluster_tolerance", number(&PerceptionRequest::cluster_tolerance)},
      {"min_cluster_size", number(&PerceptionRequest::min_cluster_size)},
      {"max_cluster_size", number(&PerceptionRequest::max_cluster_size)},
      {"max_float_height", number(&PerceptionRequest::max_float_height)},
      {"split_touching", number(&PerceptionRequest::split_touching)},
      {"split_voxel", number(&PerceptionRequest::split_voxel)},
      {"split_seed", number(&PerceptionRequest::split_seed)},
      {"split_concavity", number(&PerceptionRequest::split_concavity)},
      {"split_min_fraction", number(&PerceptionRequest::split_min_fraction)},
      {"inlier_distance", number(&PerceptionRequest::inlier_distance)},
      {"alpha", number(&PerceptionRequest::alpha)},
      {"th1", number(&PerceptionRequest::th1)},
      {"th2", number(&PerceptionRequest::th2)},
      {"iterations", number(&PerceptionRequest::iterations)},
      {"score_sample", number(&PerceptionRequest::score_sample)},
      {"complexity_margin", number(&PerceptionRequest::complexity_margin)},
      {"min_cone_half_angle", number(&PerceptionRequest::min_cone_half_angle)},
      {"max_cone_half_angle", number(&PerceptionRequest::max_cone_half_angle)},
      {"max_radius_ratio", number(&PerceptionRequest::max_radius_ratio)},
      {"detect_planes", number(&PerceptionRequest::detect_planes)},
      {"detect_spheres", number(&PerceptionRequest::detect_spheres)},
      {"detect_cylinders", number(&PerceptionRequest::detect_cylinders)},
      {"detect_cones", number(&PerceptionRequest::detect_cones)},
      {"refine", number(&PerceptionRequest::refine)},
      {"refine_iterations", number(&PerceptionRequest::refine_iterations)},
      {"fit_boxes", number(&PerceptionRequest::fit_boxes)},
      {"box_angle", number(&PerceptionRequest::box_angle)},
      {"extend_to_table", number(&PerceptionRequest::extend_to_table)},
      {"seed", number(&PerceptionRequest::seed)},
      {"threads", number(&PerceptionRequest::threads)},
  };
  return table;
}

void require(bool ok, const std::string& field, const std::string& rule, double value) {
  if (!ok) {
    std::ostringstream message;
    message << field << ": " << rule << ", got " << value;
    throw InputError(message.str());
  }
}

}  // namespace

void set_param(PerceptionRequest& request, const std::string& name_equals_value) {
  const std::string where = "--param " + name_equals_value;
  const auto equals = name_equals_value.find('=');
  if (equals == std::string::npos) throw InputError(where + ": expected name=value");
  const std::string name = trim(name_equals_value.substr(0, equals));
  const std::string value = trim(name_equals_value.substr(equals + 1));
  const auto& table = setters();
  const auto setter = table.find(name);
  if (setter == table.end()) {
    std::string known;
    for (const auto& entry : table) known += (known.empty() ? "" : ", ") + entry.first;
    throw InputError(where + ": unknown parameter '" + name + "' (known: " + known + ")");
  }
  PerceptionRequest changed = request;
  setter->second(changed, value, where);
  try {
    validate(changed);
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
  request = changed;
}

void validate(const PerceptionRequest& r) {
  require(r.normal_neighbours >= 3, "normal_neighbours", "must be at least 3", r.normal_neighbours);
  if (r.viewpoint) {
    require(r.viewpoint->allFinite(), "viewpoint", "must be finite", r.viewpoint->norm());
  }
  if (r.up) {
    require(r.up->allFinite() && r.up->norm() > 0.0, "up", "must be a finite non-zero vector",
            r.up->norm());
  }
  require(r.plane_angle > 0.0 && r.plane_angle < M_PI / 2, "plane_angle",
          "must be in (0, pi/2) rad", r.plane_angle);
  require(r.plane_distance > 0.0, "plane_distance", "must be positive", r.plane_distance);
  require(r.plane_normal_angle > 0.0 && r.plane_normal_angle <= M_PI / 2, "plane_normal_angle",
          "must be in (0, pi/2] rad", r.plane_normal_angle);
  require(r.plane_iterations >= 1, "plane_iterations", "must be at least 1", r.plane_iterations);
  require(r.plane_sample_points >= 100, "plane_sample_points", "must be at least 100",
          r.plane_sample_points);
  require(r.plane_min_fraction >= 0.0 && r.plane_min_fraction <= 1.0, "plane_min_fraction",
          "must be in [0, 1]", r.plane_min_fraction);
  require(r.prism_min_height >= 0.0, "prism_min_height", "must not be negative",
          r.prism_min_height);
  require(r.prism_max_height > r.prism_min_height, "prism_max_height",
          "must exceed prism_min_height", r.prism_max_height);
  require(r.cluster_tolerance > 0.0, "cluster_tolerance", "must be positive", r.cluster_tolerance);
  require(r.min_cluster_size >= 1, "min_cluster_size", "must be at least 1", r.min_cluster_size);
  require(r.max_cluster_size >= r.min_cluster_size, "max_cluster_size",
          "must be at least min_cluster_size", r.max_cluster_size);
  require(r.split_voxel > 0.0, "split_voxel", "must be positive", r.split_voxel);
  require(r.split_seed >= r.split_voxel, "split_seed", "must be at least split_voxel",
          r.split_seed);
  require(r.split_concavity >= 0.0 && r.split_concavity < M_PI / 2, "split_concavity",
          "must be in [0, pi/2) rad", r.split_concavity);
  require(r.split_min_fraction >= 0.0 && r.split_min_fraction <= 1.0, "split_min_fraction",
          "must be in [0, 1]", r.split_min_fraction);
  require(r.inlier_distance > 0.0, "inlier_distance", "must be positive", r.inlier_distance);
  require(r.alpha > 0.0 && r.alpha <= M_PI / 2, "alpha", "must be in (0, pi/2] rad", r.alpha);
  require(r.th1 > 0.0 && r.th1 <= 1.0, "th1", "must be in (0, 1]", r.th1);
  require(r.th2 > 0.0 && r.th2 <= 1.0, "th2", "must be in (0, 1]", r.th2);
  require(r.iterations >= 1, "iterations", "must be at least 1", r.iterations);
  require(r.score_sample >= 10, "score_sample", "must be at least 10", r.score_sample);
  require(r.complexity_margin >= 0.0, "complexity_margin", "must not be negative",
          r.complexity_margin);
  require(r.min_cone_half_angle > 0.0 && r.min_cone_half_angle < r.max_cone_half_angle,
          "min_cone_half_angle", "must be in (0, max_cone_half_angle)", r.min_cone_half_angle);
  require(r.max_cone_half_angle < M_PI / 2, "max_cone_half_angle", "must be below pi/2 rad",
          r.max_cone_half_angle);
  require(r.max_radius_ratio > 0.0, "max_radius_ratio", "must be positive", r.max_radius_ratio);
  require(r.refine_iterations >= 0, "refine_iterations", "must not be negative",
          r.refine_iterations);
  require(r.box_angle > 0.0 && r.box_angle < M_PI / 4, "box_angle", "must be in (0, pi/4) rad",
          r.box_angle);
  require(r.threads >= 0 && r.threads <= kMaxThreads, "threads",
          "must be within [0, 256] (0 = all hardware threads)", r.threads);
}

}  // namespace primgrasp::perception
