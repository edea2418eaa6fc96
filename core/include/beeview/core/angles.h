// beeview core: the angle constants and conversions every library uses.
// Angles are in degrees in every public interface (names end in _deg);
// radians only inside computations.
#pragma once

namespace beeview {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

// Degrees to radians and back (any finite value; NaN stays NaN).
constexpr double deg_to_rad(double deg) { return deg * kDegToRad; }
constexpr double rad_to_deg(double rad) { return rad * kRadToDeg; }

}  // namespace beeview
