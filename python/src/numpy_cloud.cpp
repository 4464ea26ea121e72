#include "numpy_cloud.hpp"

#include <pybind11/pybind11.h>

#include <string>

namespace py = pybind11;

namespace primgrasp::python {

namespace {

std::string shape_text(const py::array& a) {
  std::string text = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) text += (d ? ", " : "") + std::to_string(a.shape(d));
  return text + (a.ndim() == 1 ? ",)" : ")");
}

}  // namespace

perception::Cloud cloud_from_array(const py::array& points) {
  const bool floats =
      py::isinstance<py::array_t<float>>(points) || py::isinstance<py::array_t<double>>(points);
  const bool shaped = (points.ndim() == 2 || points.ndim() == 3) &&
                      points.shape(points.ndim() - 1) == 3 && points.size() > 0;
  if (!floats || !shaped)
    throw py::value_error("cloud: expected an (N,3) or (H,W,3) array of floats, got shape " +
                          shape_text(points) + " of dtype " + std::string(py::str(points.dtype())));
  const auto xyz = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(points);
  perception::Cloud cloud;
  const bool organized = points.ndim() == 3;
  cloud.height = organized ? static_cast<std::uint32_t>(points.shape(0)) : 1;
  cloud.width = static_cast<std::uint32_t>(organized ? points.shape(1) : points.shape(0));
  cloud.points.resize(static_cast<std::size_t>(cloud.width) * cloud.height);
  const float* data = xyz.data();
  bool dense = true;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    cloud.points[i] = perception::CloudPoint(data[3 * i], data[3 * i + 1], data[3 * i + 2]);
    dense = dense && std::isfinite(data[3 * i]) && std::isfinite(data[3 * i + 1]) &&
            std::isfinite(data[3 * i + 2]);
  }
  cloud.is_dense = dense;
  return cloud;
}

py::array_t<float> cloud_to_array(const perception::Cloud& cloud) {
  py::array_t<float> out({static_cast<py::ssize_t>(cloud.height),
                          static_cast<py::ssize_t>(cloud.width), py::ssize_t{3}});
  float* data = out.mutable_data();
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    data[3 * i] = cloud.points[i].x;
    data[3 * i + 1] = cloud.points[i].y;
    data[3 * i + 2] = cloud.points[i].z;
  }
  return out;
}

}  // namespace primgrasp::python
