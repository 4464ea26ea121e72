#include <cmath>
#include <primgrasp/camera/camera_intrinsics.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/format_number.hpp>
#include <primgrasp/objects/limits.hpp>

namespace primgrasp {

void validate(const CameraIntrinsics& intrinsics, const std::string& where) {
  if (intrinsics.width <= 0 || intrinsics.width > kMaxImageSide)
    throw InputError(where + ".width: must be within [1, 16384] pixels, got " +
                     std::to_string(intrinsics.width));
  if (intrinsics.height <= 0 || intrinsics.height > kMaxImageSide)
    throw InputError(where + ".height: must be within [1, 16384] pixels, got " +
                     std::to_string(intrinsics.height));
  if (double(intrinsics.width) * intrinsics.height > kMaxImagePixels)
    throw InputError(where + ": width x height must be at most 8192 x 8192 pixels, got " +
                     std::to_string(intrinsics.width) + " x " + std::to_string(intrinsics.height));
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
