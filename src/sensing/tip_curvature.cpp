#include "tentacle/sensing/tip_curvature.hpp"

#include <stdexcept>
#include <string>

namespace tentacle {

TipCurvatureModel compile_tip_curvature(double L_s, const BackboneBasis& basis, double l) {
  if (!(L_s > 0) || L_s > l)
    throw std::invalid_argument("compile_tip_curvature: L_s = " + std::to_string(L_s) + ", expected 0 < L_s <= l");
  TipCurvatureModel t;
  t.length = L_s;
  t.P = (point_weights(basis, l) - point_weights(basis, l - L_s)) / L_s;
  return t;
}

}  // namespace tentacle
