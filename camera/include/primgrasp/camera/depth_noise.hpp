#pragma once
/// The depth noise of a structured-light sensor (Kinect-like): axial Gaussian noise that grows
/// with the square of the depth, followed by the quantisation of the disparity.
#include <string>

namespace primgrasp {

/// sigma(z) = axial_sigma_at_1m * (z / 1 m)^2 (Gaussian, along the ray, in depth z), then the
/// depth is turned into a disparity d = f * b / z (pixels), rounded to a multiple of
/// `subpixel` and turned back. Near depth z the quantisation step is
/// dz = z^2 * subpixel / (f * b); with the defaults 3.2 mm at 1 m, 12.7 mm at 2 m.
/// f and b belong to the sensor's depth camera and do not change with the render's intrinsics.
struct DepthNoiseModel {
  double axial_sigma_at_1m = 1.5e-3;    ///< m at z = 1 m, >= 0 (0: no Gaussian noise)
  double baseline = 0.075;              ///< m, projector-camera baseline b, > 0
  double disparity_focal_length = 525;  ///< pixels, f of the disparity, > 0
  double subpixel = 1.0 / 8.0;          ///< pixels, disparity resolution, >= 0 (0: none)
};

/// Throws InputError "<where>.<field>: ..." on a negative or non-finite parameter.
void validate(const DepthNoiseModel& model, const std::string& where = "noise");

/// Standard deviation of the Gaussian part at depth z (m).
double axial_sigma(const DepthNoiseModel& model, double z);

/// Depth step of the disparity quantisation at depth z (m); 0 when subpixel = 0.
double quantisation_step(const DepthNoiseModel& model, double z);

/// The measured depth's standard deviation predicted at depth z: the Gaussian part and the
/// uniform quantisation error, independent: sqrt(sigma^2 + dz^2 / 12) (m). The noise test
/// holds renders to this.
double depth_sigma(const DepthNoiseModel& model, double z);

/// The depth z after the disparity quantisation (z itself when subpixel = 0).
double quantise_depth(const DepthNoiseModel& model, double z);

}  // namespace primgrasp
