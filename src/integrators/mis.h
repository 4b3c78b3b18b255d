// Multiple importance sampling weights (Veach 1995): the power heuristic with exponent
// `power` (2 by default; 1 is the balance heuristic).
#pragma once
#include <cmath>

namespace musa {

struct MisHeuristic {
    float power = 2;
    /// The weight of a sample drawn with density a against one other technique (b).
    float operator()(float a, float b) const { return (*this)(a, b, 0); }
    /// The weight of a sample drawn with density a against techniques with b and c.
    float operator()(float a, float b, float c) const {
        if (power == 1) return a / (a + b + c);
        float pa, pb, pc;
        if (power == 2) {  // the default: no pow on the hot path
            pa = a * a, pb = b * b, pc = c * c;
        } else {
            pa = std::pow(a, power), pb = std::pow(b, power), pc = c > 0 ? std::pow(c, power) : 0;
        }
        if (!std::isfinite(pa)) return 1;
        return pa / (pa + pb + pc);
    }
};

}  // namespace musa
