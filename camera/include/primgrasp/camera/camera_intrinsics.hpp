#pragma once
/// Pinhole intrinsics of the virtual depth camera.
#include <string>

namespace primgrasp {

/// A pinhole camera without distortion. Pixel (u, v) (column, row, from the top-left pixel's
/// centre) sees the ray through ((u - cx) / fx, (v - cy) / fy, 1) in the camera frame
/// (+z forward, +x right, +y down). The defaults are a Kinect / Xtion at VGA.
struct CameraIntrinsics {
  int width = 640;    ///< pixels, > 0
  int height = 480;   ///< pixels, > 0
  double fx = 525.0;  ///< focal length in pixels along u, > 0
  double fy = 525.0;  ///< focal length in pixels along v, > 0
  double cx = 319.5;  ///< principal point, pixels (finite)
  double cy = 239.5;  ///< principal point, pixels (finite)
};

/// Throws InputError "<where>.<field>: must be ..., got <value>" unless width, height, fx, fy
/// are positive and cx, cy finite.
void validate(const CameraIntrinsics& intrinsics, const std::string& where = "intrinsics");

/// The intrinsics scaled to width x height = (scale * width, scale * height) (e.g. 0.5 for
/// QVGA: 320x240, fx 262.5, cx 159.75); the principal point keeps its place in the image.
CameraIntrinsics scaled(const CameraIntrinsics& intrinsics, double scale);

}  // namespace primgrasp
