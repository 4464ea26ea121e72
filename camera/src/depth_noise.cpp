#include <cmath>
#include <limits>
#include <primgrasp/camera/depth_noise.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/format_number.hpp>

namespace primgrasp {

void validate(const DepthNoiseModel& model, const std::string& where) {
  if (!(std::isfinite(model.axial_sigma_at_1m) && model.axial_sigma_at_1m >= 0))
    throw InputError(where + ".axial_sigma_at_1m: must be finite and >= 0 (m), got " +
                     format_number(model.axial_sigma_at_1m));
  if (!(std::isfinite(model.baseline) && model.baseline > 0))
    throw InputError(where + ".baseline: must be positive (m), got " +
                     format_number(model.baseline));
  if (!(std::isfinite(model.disparity_focal_length) && model.disparity_focal_length > 0))
    throw InputError(where + ".disparity_focal_length: must be positive (pixels), got " +
                     format_number(model.disparity_focal_length));
  if (!(std::isfinite(model.subpixel) && model.subpixel >= 0))
    throw InputError(where + ".subpixel: must be finite and >= 0 (pixels), got " +
                     format_number(model.subpixel));
}

double axial_sigma(const DepthNoiseModel& model, double z) {
  return model.axial_sigma_at_1m * z * z;  // z in metres: (z / 1 m)^2
}

double quantisation_step(const DepthNoiseModel& model, double z) {
  // d = f b / z  =>  |dz/dd| = z^2 / (f b); one disparity step is `subpixel` pixels.
  return z * z * model.subpixel / (model.disparity_focal_length * model.baseline);
}

double depth_sigma(const DepthNoiseModel& model, double z) {
  const double sigma = axial_sigma(model, z);
  const double step = quantisation_step(model, z);
  return std::sqrt(sigma * sigma + step * step / 12.0);
}

double quantise_depth(const DepthNoiseModel& model, double z) {
  if (model.subpixel <= 0 || !(z > 0)) return z;
  const double fb = model.disparity_focal_length * model.baseline;
  const double disparity = std::round(fb / z / model.subpixel) * model.subpixel;
  if (disparity <= 0) return std::numeric_limits<double>::infinity();  // beyond the sensor
  return fb / disparity;
}

}  // namespace primgrasp
