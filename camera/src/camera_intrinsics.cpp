#include <cmath>
#include <primgrasp/camera/camera_intrinsics.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/format_number.hpp>

namespace primgrasp {

void validate(const CameraIntrinsics& intrinsics, const std::string& where) {
  if (intrinsics.width <= 0)
    throw InputError(where + ".width: must be a positive number of pixels, got " +
                     std::to_string(intrinsics.width));
  if (intrinsics.height <= 0)
    throw InputError(where + ".height: must be a positive number of pixels, got " +
                     std::to_string(intrinsics.height));
  if (!(std::isfinite(intrinsics.fx) && intrinsics.fx > 0))
    throw InputError(where + ".fx: focal length must be positive (pixels), got " +
                     format_number(intrinsics.fx));
  if (!(std::isfinite(intrinsics.fy) && intrinsics.fy > 0))
    throw InputError(where + ".fy: focal length must be positive (pixels), got " +
                     format_number(intrinsics.fy));
  if (!std::isfinite(intrinsics.cx))
    throw InputError(where + ".cx: must be finite, got " + format_number(intrinsics.cx));
  if (!std::isfinite(intrinsics.cy))
    throw InputError(where + ".cy: must be finite, got " + format_number(intrinsics.cy));
}

CameraIntrinsics scaled(const CameraIntrinsics& intrinsics, double scale) {
  if (!(std::isfinite(scale) && scale > 0))
    throw InputError("scale: must be positive, got " + format_number(scale));
  CameraIntrinsics out = intrinsics;
  out.width = static_cast<int>(std::lround(intrinsics.width * scale));
  out.height = static_cast<int>(std::lround(intrinsics.height * scale));
  out.fx = intrinsics.fx * scale;
  out.fy = intrinsics.fy * scale;
  // Pixel centres sit at integers: the image edge is at -0.5, which scales with the image.
  out.cx = (intrinsics.cx + 0.5) * scale - 0.5;
  out.cy = (intrinsics.cy + 0.5) * scale - 0.5;
  return out;
}

}  // namespace primgrasp
