// Large deflection: the elastica of the beam on two rollers (the rig's geometry fixes the size) and
// the form that scales its correction by one bounded factor.
#include "compare/diagnosis/mechanisms/common.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gsl/gsl_integration.h>

namespace straw::diagnosis {

// Large deflection of a beam on two rollers under a central load (the elastica; Frisch-Fay,
// Flexible Bars, 1962, ch. 3, with the contact geometry of the rig).  Half beam, arc length s
// from midspan, slope theta(s), theta(0) = 0 (symmetry).  The roller (radius r_s) touches the
// lower surface where the beam's normal passes through the roller's centre, so the reaction
// (frictionless: normal to the beam, vertical part P/2) acts along that normal through the
// neutral-axis point at height c = D/2 above the contact: it carries no moment there, and its
// horizontal distance to midspan is a = L/2 - (r_s + c) sin(theta_e), theta_e the end slope.
// EI theta' = (P/2) [(a - x) + (y_e - y) tan theta_e]; differentiating and integrating once with
// theta'(end) = 0:  theta'^2 / 2 = alpha sin(theta_e - theta) / cos(theta_e), alpha = P/(2EI).
// With phi = theta_e - theta and ds = dtheta / theta':
//   a       = sqrt(cos theta_e / (2 alpha)) I_c,  I_c = int_0^theta_e cos(theta_e - phi) / sqrt(sin phi) dphi
//   delta_b = sqrt(cos theta_e / (2 alpha)) I_s,  I_s = int_0^theta_e sin(theta_e - phi) / sqrt(sin phi) dphi
// so P = EI cos(theta_e) I_c^2 / a^2 and delta_b = a I_s / I_c.  The crosshead also follows the
// drop of the neutral-axis end point on the roller: x = delta_b + (r_s + c)(1 - cos theta_e).
// Small theta_e: I_c = 2 sqrt(theta_e), I_s = (4/3) theta_e^(3/2), x = L theta_e / 3, P = 48 EI x / L^3
// (Eq. 6).  To first order the shorter lever stiffens the beam by 18 (r_s + c) x / L^2 and the drop
// on the rollers takes back 4.5 (r_s + c) x / L^2: ratio ~ 1 + 13.5 (r_s + c) x / L^2; the rotation
// of the reactions softens it at second order.
ElasticaTable elastica_on_rollers(double L, double r_s, double c, double q_max) {
  gsl_integration_glfixed_table* gl = gsl_integration_glfixed_table_alloc(48);
  auto integrals = [&](double te, double& Ic, double& Is) {
    // phi = t^2 removes the 1/sqrt(sin phi) singularity: dphi / sqrt(sin phi) = 2 t dt / sqrt(sin t^2).
    Ic = Is = 0;
    const double T = std::sqrt(te);
    for (std::size_t k = 0; k < 48; ++k) {
      double t, w;
      gsl_integration_glfixed_point(0, T, k, &t, &w, gl);
      const double ph = t * t;
      const double jac = ph > 0 ? 2 * t / std::sqrt(std::sin(ph)) : 2.0;
      Ic += w * jac * std::cos(te - ph);
      Is += w * jac * std::sin(te - ph);
    }
  };
  std::vector<double> qs{0.0}, rs{1.0};
  const double rc = r_s + c;
  for (int k = 1; k <= 4000; ++k) {
    const double te = 1.2 * k / 4000.0;  // end slope up to 1.2 rad
    double Ic, Is;
    integrals(te, Ic, Is);
    const double a = 0.5 * L - rc * std::sin(te);
    if (a <= 0) break;
    const double x = a * Is / Ic + rc * (1 - std::cos(te));
    const double P_over_EI = std::cos(te) * Ic * Ic / (a * a);
    const double q = x / L;
    if (q <= qs.back()) break;  // past the slip-through point: no longer monotone
    qs.push_back(q);
    rs.push_back(P_over_EI / (48.0 * x / (L * L * L)));
    if (q > q_max) break;
  }
  gsl_integration_glfixed_table_free(gl);
  ElasticaTable t;
  const int n = 400;
  t.q_step = std::max(q_max, 1e-6) / n;
  for (int k = 0; k <= n; ++k) {
    const double q = k * t.q_step;
    auto it = std::lower_bound(qs.begin(), qs.end(), q);
    if (it == qs.end()) { t.ratio.push_back(rs.back()); continue; }
    const std::size_t i = static_cast<std::size_t>(it - qs.begin());
    if (i == 0) { t.ratio.push_back(rs[0]); continue; }
    const double w = (q - qs[i - 1]) / (qs[i] - qs[i - 1]);
    t.ratio.push_back(rs[i - 1] + w * (rs[i] - rs[i - 1]));
  }
  return t;
}

double ElasticaTable::operator()(double q) const {
  if (ratio.empty()) return 1;
  const double k = std::max(0.0, q) / q_step;
  const std::size_t i = static_cast<std::size_t>(k);
  if (i + 1 >= ratio.size()) return ratio.back();
  const double w = k - static_cast<double>(i);
  return ratio[i] + w * (ratio[i + 1] - ratio[i]);
}

}  // namespace straw::diagnosis

namespace straw::diagnosis::mechanisms {

namespace {

// Large deflection: the size follows from the rig (elastica_on_rollers above, per test: span,
// support radius, section depth); the one parameter is a bounded factor phi in [0.5, 2] on the
// theory's correction, F = k delta (1 + phi (R(delta/L) - 1)).
class LargeDeflection : public Mechanism {
 public:
  std::string id() const override { return "large_deflection"; }
  std::string form() const override {
    return "the elastica of the beam on two rollers (frictionless, contact point moving with the "
           "end slope), F = k delta (1 + phi (R(delta/L; (r_s + D/2)/L) - 1)), phi in [0.5, 2]";
  }
  void configure(const Series& s) override {
    tables_.clear();
    for (const auto& t : s.tests) {
      double umax = 0;
      for (std::size_t i = 0; i < t.analysed; ++i)
        umax = std::max(umax, std::abs(t.recording.displacement_m[i] - t.recording.displacement_m[0]));
      tables_.push_back(elastica_on_rollers(t.span_m, 0.5 * t.support_diameter_m,
                                            0.5 * s.specimens[t.specimen].section.depth_m,
                                            1.5 * umax / t.span_m + 0.01));
    }
  }
  std::vector<ParameterSpec> parameters() const override {
    return {{"geometry_factor", Transform::bounded, 1.0, 1.0, 0.5, 2.0,
             "the theory of the deflected beam on its supports fixes the size; a factor 0.5-2 "
             "covers contact flattening and shear of the end regions"}};
  }
  std::string left_out() const override {
    return "geometric nonlinearity of the deflected beam on its supports: the contact points move "
           "along the rollers with the end slope (shorter lever) and the reactions rotate";
  }
  std::string signature() const override {
    return "a reversible curvature of the force-deflection curve growing with deflection/span, of "
           "the size the rig's geometry gives (stiffening by ~13.5 (r_s + D/2) delta / L^2)";
  }
  std::vector<std::vector<double>> starts(const Series&) const override { return {{1.0}}; }
  Identifiability identifiability(const Series& s) const override {
    const double r = scale_of(s).max_relative_deflection;
    if (r < 0.01)
      return {false, "not identifiable: deflections stay below 1 % of the span, where the "
                     "geometric correction is below the noise; test to larger deflection"};
    bool known = true;
    for (const auto& t : s.tests) known = known && t.support_diameter_m > 0;
    char b[120];
    std::snprintf(b, sizeof b, "%.3g", r);
    std::string st = std::string("size fixed by the rig's geometry up to a factor 0.5-2 (largest "
                                 "deflection/span ") + b + ")";
    if (!known)
      st += "; support diameter not recorded for every test: knife-edge supports assumed there "
            "(only the section's half-depth moves the contact), record support_diameter_mm";
    st += "; the nose enters only if the beam wraps it (midspan radius L^2/(12 delta) below the "
          "nose radius + D/2)";
    return {true, st};
  }
  double factor(double delta, const State&, const TestContext& c, const double* p) const override {
    if (c.test >= tables_.size()) return 1.0;
    return 1.0 + p[0] * (tables_[c.test](delta / c.span) - 1.0);
  }

 private:
  std::vector<ElasticaTable> tables_;
};

}  // namespace

std::unique_ptr<Mechanism> make_large_deflection() { return std::make_unique<LargeDeflection>(); }

}  // namespace straw::diagnosis::mechanisms
