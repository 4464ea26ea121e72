#pragma once
/// The bounds primgrasp holds its inputs to, so that every call ends in bounded time and memory;
/// beyond them the readers and requests throw InputError naming the value and the limit
/// (README, "Limits"). Each is far above what a tabletop scene needs.
namespace primgrasp {

/// Most worker threads a request may ask for (`threads`; 0 = all cores). TBB and OpenMP fail
/// inside their pools for absurd counts (100,000 segfaults).
inline constexpr int kMaxThreads = 256;

/// Largest rendered image side (pixels) and image size (width x height): 8192 x 8192 is 2 GiB of
/// points and depths.
inline constexpr int kMaxImageSide = 16384;
inline constexpr double kMaxImagePixels = 8192.0 * 8192.0;

/// Largest |coordinate| and size of a scene's geometry (metres, after --units): a radius of
/// 1e308 makes the candidate grid and the hull sampling unbounded.
inline constexpr double kMaxSceneExtent = 1000.0;

/// Largest size of a hand link's collision primitive (metres: a box side, a cylinder's length
/// or diameter, a sphere's diameter). A hand spans well under it (the BH8-282 about 0.3 m), and
/// a link's tessellation grows with the square root of its size per circle.
inline constexpr double kMaxHandLinkSize = 1.0;

/// Most primitives one object of a scene may have (each grasp closing tests every one of them).
inline constexpr int kMaxPrimitivesPerObject = 256;

}  // namespace primgrasp
