#include "core/direction_cone.h"
#include <algorithm>
#include "core/transform.h"

namespace musa {

DirectionCone DirectionCone::unite(const DirectionCone &a, const DirectionCone &b) {
    if (a.empty()) return b;
    if (b.empty()) return a;
    if (a.isAll() || b.isAll()) return all();
    const double pi = 3.14159265358979323846;
    double ta = std::acos(std::clamp(double(a.cosTheta), -1.0, 1.0)), tb = std::acos(std::clamp(double(b.cosTheta), -1.0, 1.0));
    double td = std::acos(std::clamp(double(dot(a.w, b.w)), -1.0, 1.0));
    if (std::min(td + tb, pi) <= ta) return a;  // b inside a
    if (std::min(td + ta, pi) <= tb) return b;
    // The cone spanning both: half-angle (ta + td + tb) / 2, its axis a.w turned toward b.w.
    double to = 0.5 * (ta + td + tb);
    if (to >= pi) return all();
    double tr = to - ta;
    Vec3f axis = cross(a.w, b.w);
    if (!(length(axis) > 0)) return all();  // opposite axes (equal ones were handled above)
    Vec3f w = Transform::rotate(degrees(float(tr)), axis).vector(a.w);
    // (rounded outward a little, so that both cones' edges stay inside)
    return {normalize(w), float(std::cos(std::min(pi, to + 1e-5)))};
}

}  // namespace musa
