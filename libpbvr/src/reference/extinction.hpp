// pbvr reference: the extinction of both density models and its integral in
// closed form.
//
// Along a piece of a ray on which the TF opacity alpha is linear in the ray
// parameter t (from alpha0 at t = a to alpha1 at t = a + h), the optical depth
// from a to a + lambda * h (lambda in [0, 1]) is:
//  * paper, perspective: sigma = scale * alpha * t^2, scale = rho cos^3(theta) / (f l)^2;
//    the integral of a cubic, a polynomial in lambda;
//  * paper, orthographic: sigma = scale * alpha, scale = rho * A_sub;
//  * opacity-correct: sigma = -ln(1 - alpha) * scale, scale = 1 / unitDistance;
//    lambda h times the mean of -ln(1 - alpha) over the piece (meanNegLogOneMinus).
#pragma once

#include <cmath>

namespace pbvr::detail {

enum class ExtinctionKind { PaperPerspective, PaperOrthographic, OpacityCorrect };

struct Extinction {
  ExtinctionKind kind = ExtinctionKind::OpacityCorrect;
  double scale = 1.0;
};

/// The mean of -ln(1 - alpha) while alpha runs linearly from a0 to a1 (both in
/// [0, 1)), accurate to a few ulps relative. With q = 1 - alpha, qm the mean
/// of q and r = (q1 - q0) / (2 qm) (|r| < 1):
///   mean(-ln q) = -ln qm + S(r),  S(r) = 1 - ((1+r) ln(1+r) - (1-r) ln(1-r)) / (2r)
///                                      = sum_{k>=1} r^(2k) / (2k (2k+1)).
/// The closed form of S loses its relative accuracy as r -> 0 (1 - F(r) cancels);
/// below |r| = 1/4 the series is used instead: the closed form's absolute
/// error ~2e-16 is then at most 2e-16 / (r^2 / 6) < 2e-14 relative to S, and 12
/// terms of the series leave a remainder below 4e-17 relative to S at |r| < 1/4.
inline double meanNegLogOneMinus(double a0, double a1) {
  const double am = 0.5 * (a0 + a1);
  const double r = 0.5 * (a1 - a0) / (1.0 - am);
  double excess;
  if (std::fabs(r) < 0.25) {
    // Horner on r^2 with the coefficients 1 / (2k (2k + 1)), k = 12 .. 1.
    const double r2 = r * r;
    double sum = 0.0;
    for (int k = 12; k >= 1; --k) sum = sum * r2 + 1.0 / (2.0 * k * (2.0 * k + 1.0));
    excess = sum * r2;
  } else {
    excess = 1.0 - ((1.0 + r) * std::log1p(r) - (1.0 - r) * std::log1p(-r)) / (2.0 * r);
  }
  return -std::log1p(-am) + excess;
}

/// Optical depth from t = a to t = a + lambda * h, alpha linear from alpha0 at a
/// to alpha1 at a + h.
inline double opticalDepth(const Extinction& e, double a, double h, double alpha0, double alpha1,
                           double lambda) {
  const double slope = alpha1 - alpha0;  // per unit lambda
  switch (e.kind) {
    case ExtinctionKind::PaperPerspective: {
      // h * int_0^lambda (A + B mu) (a + h mu)^2 dmu, A = alpha0, B = slope.
      const double c0 = alpha0 * a * a;
      const double c1 = 2.0 * alpha0 * a * h + slope * a * a;
      const double c2 = alpha0 * h * h + 2.0 * slope * a * h;
      const double c3 = slope * h * h;
      return e.scale * h * lambda *
             (c0 + lambda * (c1 / 2.0 + lambda * (c2 / 3.0 + lambda * (c3 / 4.0))));
    }
    case ExtinctionKind::PaperOrthographic:
      return e.scale * h * lambda * (alpha0 + 0.5 * lambda * slope);
    case ExtinctionKind::OpacityCorrect:
      break;
  }
  return e.scale * h * lambda * meanNegLogOneMinus(alpha0, alpha0 + lambda * slope);
}

/// Extinction per unit length at parameter t where the opacity is alpha.
inline double extinctionAt(const Extinction& e, double t, double alpha) {
  switch (e.kind) {
    case ExtinctionKind::PaperPerspective:
      return e.scale * alpha * t * t;
    case ExtinctionKind::PaperOrthographic:
      return e.scale * alpha;
    case ExtinctionKind::OpacityCorrect:
      break;
  }
  return -std::log1p(-alpha) * e.scale;
}

}  // namespace pbvr::detail
