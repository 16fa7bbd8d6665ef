#pragma once
// Procedural textures of the rendered stereo orchards (internal to
// core/synth): each material's albedo as a function of the world point, so
// both cameras of a pair see the same pattern on a surface, which is what a
// matcher needs (real bark, soil and grass are textured; flat colours are
// not). The pattern is fractal value noise; octaves finer than twice the
// pixel's footprint fade to their mean, so far surfaces do not alias into
// noise that differs between the two views.
#include <Eigen/Core>
#include <cstdint>

#include "synth/orchard_scene.h"

namespace orchard::synth {

inline constexpr std::uint32_t kSoilColour = 0x82694B;
// Lighting: radiance = albedo * (ambient + sun * cos(incidence) * lit).
inline constexpr double kAmbient = 0.45;
inline constexpr double kSunStrength = 0.75;

// Fractal value noise in [0, 1]: `octaves` octaves from `wavelength` (m,
// per axis: a bark streak is long in z) down, each half the last.
double fractalNoise(const Eigen::Vector3d& p, const Eigen::Vector3d& wavelength, int octaves, double footprint,
                    std::uint32_t salt);

// RGB albedo in [0, 1] of a surface of `part` with base colour 0xRRGGBB at
// world point p; footprint = the pixel's size on it (m).
Eigen::Vector3d surfaceAlbedo(SynthLabel part, std::uint32_t base, const Eigen::Vector3d& p, double footprint);
// RGB radiance of the sky along a world direction (z up): a gradient from a
// pale horizon to a blue zenith with faint clouds. It depends on the
// direction only, so it lies at infinity (disparity 0) for a matcher.
Eigen::Vector3d skyColour(const Eigen::Vector3d& dir);
// Below the horizon where the traced world ends: far ground in haze.
Eigen::Vector3d hazeColour();

}  // namespace orchard::synth
