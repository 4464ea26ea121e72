#pragma once
/// Clouds between numpy and perception: an (N,3) array is an unorganized cloud, an (H,W,3)
/// array an organized one (row-major, NaN for invalid pixels), float32 or float64, metres in
/// the camera frame (+z forward, +x right, +y down).
#include <pybind11/numpy.h>

#include <primgrasp/perception/cloud.hpp>

namespace primgrasp::python {

/// Throws ValueError "cloud: expected an (N,3) or (H,W,3) array of floats, got shape (5, 2)"
/// for another shape or an empty array.
perception::Cloud cloud_from_array(const pybind11::array& points);

/// The cloud as an (H,W,3) float32 array (an unorganized cloud: (1,N,3)).
pybind11::array_t<float> cloud_to_array(const perception::Cloud& cloud);

}  // namespace primgrasp::python
