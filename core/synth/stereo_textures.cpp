#include "synth/stereo_textures.h"

#include <algorithm>
#include <cmath>

namespace orchard::synth {
namespace {

double lattice(std::int64_t x, std::int64_t y, std::int64_t z, std::uint32_t salt) {
  std::uint64_t h = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull ^
                    static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4Full ^
                    static_cast<std::uint64_t>(z) * 0x165667B19E3779F9ull ^ (std::uint64_t{salt} << 32);
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 29;
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

double smooth(double t) { return t * t * (3 - 2 * t); }

// Trilinear value noise in [0, 1] on the unit lattice.
double valueNoise(const Eigen::Vector3d& p, std::uint32_t salt) {
  const double fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z());
  const auto x = static_cast<std::int64_t>(fx), y = static_cast<std::int64_t>(fy), z = static_cast<std::int64_t>(fz);
  const double tx = smooth(p.x() - fx), ty = smooth(p.y() - fy), tz = smooth(p.z() - fz);
  double c[2][2];
  for (int j = 0; j < 2; ++j)
    for (int k = 0; k < 2; ++k) {
      const double a = lattice(x, y + j, z + k, salt), b = lattice(x + 1, y + j, z + k, salt);
      c[j][k] = a + (b - a) * tx;
    }
  const double c0 = c[0][0] + (c[1][0] - c[0][0]) * ty, c1 = c[0][1] + (c[1][1] - c[0][1]) * ty;
  return c0 + (c1 - c0) * tz;
}

Eigen::Vector3d rgbOf(std::uint32_t c) {
  return Eigen::Vector3d((c >> 16) & 0xFF, (c >> 8) & 0xFF, c & 0xFF) / 255.0;
}

}  // namespace

double fractalNoise(const Eigen::Vector3d& p, const Eigen::Vector3d& wavelength, int octaves, double footprint,
                    std::uint32_t salt) {
  double sum = 0, norm = 0, amp = 1;
  Eigen::Vector3d wl = wavelength;
  for (int o = 0; o < octaves; ++o, amp *= 0.5, wl *= 0.5) {
    // Fade an octave out as its shortest wavelength falls from 4 to 2
    // footprints (below 2 it cannot be sampled without aliasing).
    const double ratio = wl.minCoeff() / std::max(footprint, 1e-9);
    const double keep = std::clamp((ratio - 2.0) / 2.0, 0.0, 1.0);
    const double n = keep > 0 ? valueNoise(p.cwiseQuotient(wl), salt + static_cast<std::uint32_t>(o) * 101u) : 0.5;
    sum += amp * (0.5 + keep * (n - 0.5));
    norm += amp;
  }
  return sum / norm;
}

Eigen::Vector3d surfaceAlbedo(SynthLabel part, std::uint32_t base, const Eigen::Vector3d& p, double footprint) {
  const Eigen::Vector3d colour = rgbOf(base);
  auto noise = [&](double wx, double wz, int oct, std::uint32_t salt) {
    return fractalNoise(p, Eigen::Vector3d(wx, wx, wz), oct, footprint, salt);
  };
  switch (part) {
    case SynthLabel::Ground: {
      // Soil clods, and patches of dry grass over it.
      const double clods = noise(0.06, 0.06, 4, 11), patches = noise(0.8, 0.8, 2, 12);
      const double dry = std::clamp((patches - 0.45) * 3.0, 0.0, 1.0);
      const Eigen::Vector3d soil = colour * (0.55 + 0.9 * clods);
      const Eigen::Vector3d straw = Eigen::Vector3d(0.50, 0.52, 0.30) * (0.5 + 1.0 * noise(0.02, 0.02, 3, 13));
      return soil * (1 - dry) + straw * dry;
    }
    case SynthLabel::Grass: return colour * (0.45 + 1.1 * noise(0.012, 0.06, 3, 21));
    case SynthLabel::Trunk:
    case SynthLabel::Branch:  // bark: furrows running up the stem
      return colour * (0.4 + 1.2 * noise(0.018, 0.12, 4, 31));
    case SynthLabel::Foliage: return colour * (0.45 + 1.1 * noise(0.04, 0.04, 3, 41));
    case SynthLabel::Obstacle: return colour * (0.8 + 0.4 * noise(0.15, 0.15, 2, 51));
    case SynthLabel::None: break;
  }
  return colour;
}

Eigen::Vector3d skyColour(const Eigen::Vector3d& dir) {
  const double e = std::clamp(dir.z(), 0.0, 1.0);
  const Eigen::Vector3d horizon(0.82, 0.87, 0.93), zenith(0.36, 0.56, 0.86);
  const Eigen::Vector3d sky = horizon + (zenith - horizon) * std::sqrt(e);
  // Clouds: noise on the direction projected onto a plane above.
  const Eigen::Vector3d q = dir / (dir.z() + 0.15);
  const double c = std::clamp((fractalNoise(q, Eigen::Vector3d(0.6, 0.6, 0.6), 3, 0.0, 61) - 0.55) * 2.5, 0.0, 1.0);
  return sky * (1 - c) + Eigen::Vector3d(0.95, 0.95, 0.96) * c;
}

Eigen::Vector3d hazeColour() { return {0.62, 0.62, 0.60}; }

}  // namespace orchard::synth
