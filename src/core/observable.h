// The part of the joint-centre vector r a recording determines.
//
// Eq. (2) sees r only through K r (estimate/eq2.h), so a direction u of the
// sensor frame with K u = 0 in every frame is unobservable: rotation about a
// fixed axis (a hinge) leaves r's component along that axis free. The paper's
// planar pendulum, with the sensor's z on the joint axis, has u = Z; general
// 3-D motion has none. estimate/observability.h decides this from the data;
// scoring compares only the observable part of an estimate with the truth.
//
// Usage:
//   Observable planar = Observable::Planar();  // u = Z
//   planar.Part(Vec3(1, 2, 3));                // (1, 2, 0)
//   planar.AxesText();                         // "xy"
//   Observable::Full().AxesText();             // "xyz"
#ifndef JCSWEEP_CORE_OBSERVABLE_H_
#define JCSWEEP_CORE_OBSERVABLE_H_

#include <array>
#include <string>

#include "core/types.h"

namespace jcsweep {

// How close (squared sine) a sensor axis may come to u and still count as
// perpendicular to it: 1 mrad.
inline constexpr double kAxisTolerance = 1e-6;

struct Observable {
  // The unit unobservable direction in the sensor frame; zero when every
  // direction is observable.
  Vec3 unobservable = Vec3::UnitZ();

  static Observable Planar() { return Observable{}; }  // the paper's: Z unobservable
  static Observable Full() { return Observable{Vec3::Zero()}; }

  bool full() const { return unobservable == Vec3::Zero(); }
  bool about_z() const { return unobservable == Vec3::UnitZ(); }

  // Sensor axis i is observable when it is perpendicular to u (within
  // kAxisTolerance): X and Y for a hinge about Z, all three in 3-D.
  std::array<bool, 3> Axes() const {
    std::array<bool, 3> axes{};
    for (int i = 0; i < 3; ++i) axes[i] = unobservable[i] * unobservable[i] <= kAxisTolerance;
    return axes;
  }
  // The observable axes' letters: "xyz", "xy", or for a tilted hinge those
  // perpendicular to u ("" when there are none).
  std::string AxesText() const {
    std::string out;
    const std::array<bool, 3> axes = Axes();
    for (int i = 0; i < 3; ++i) {
      if (axes[i]) out += "xyz"[i];
    }
    return out;
  }
  // e without its component along u: e itself in 3-D, (e_x, e_y, 0) exactly
  // for u = Z.
  Vec3 Part(const Vec3& e) const {
    if (full()) return e;
    if (about_z()) return Vec3(e.x(), e.y(), 0.0);
    return e - unobservable * unobservable.dot(e);
  }
};

}  // namespace jcsweep

#endif  // JCSWEEP_CORE_OBSERVABLE_H_
