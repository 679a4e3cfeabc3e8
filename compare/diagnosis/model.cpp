#include "compare/diagnosis/model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include <gsl/gsl_integration.h>

#include "cases/src/bending.h"
#include "fem_reference/beam/beam_theory.h"

namespace straw::diagnosis {

double midspan_surface_strain(double delta, double depth, double span) {
  return 6.0 * depth * delta / (span * span);
}

double to_internal(const ParameterSpec& p, double v) {
  auto logit = [](double f) {
    f = std::clamp(f, 1e-6, 1 - 1e-6);
    return std::log(f / (1 - f));
  };
  switch (p.transform) {
    case Transform::identity: return v * p.internal_scale;
    case Transform::log: return std::log(v);
    case Transform::bounded: return logit((v - p.lower) / (p.upper - p.lower));
    case Transform::log_bounded:
      return logit((std::log(std::max(v, 1e-300)) - std::log(p.lower)) /
                   (std::log(p.upper) - std::log(p.lower)));
  }
  return v;
}
double to_physical(const ParameterSpec& p, double z) {
  const double f = 1.0 / (1.0 + std::exp(-z));
  switch (p.transform) {
    case Transform::identity: return z / p.internal_scale;
    case Transform::log: return std::exp(z);
    case Transform::bounded: return p.lower + (p.upper - p.lower) * f;
    case Transform::log_bounded:  // clamped: exp(log(x)) may round outside [lower, upper]
      return std::clamp(std::exp(std::log(p.lower) + (std::log(p.upper) - std::log(p.lower)) * f),
                        p.lower, p.upper);
  }
  return z;
}
double physical_derivative(const ParameterSpec& p, double z) {
  const double f = 1.0 / (1.0 + std::exp(-z)), df = f * (1 - f);
  switch (p.transform) {
    case Transform::identity: return 1.0 / p.internal_scale;
    case Transform::log: return std::exp(z);
    case Transform::bounded: return (p.upper - p.lower) * df;
    case Transform::log_bounded:
      return to_physical(p, z) * (std::log(p.upper) - std::log(p.lower)) * df;
  }
  return 1;
}
bool on_bound(const ParameterSpec& p, double z) {
  // Logistic fraction within 0.1 % of either end of the range.
  return (p.transform == Transform::bounded || p.transform == Transform::log_bounded) &&
         std::abs(z) > 6.9;
}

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

double ClosedFormBeam::compliance(double span, const Section& s, double E, double G) const {
  const double bending = beam::bending_compliance(span, E, s.second_moment());  // Eq. 6
  if (G == 0) return bending;
  // Timoshenko: L / (4 k G A) with Cowper's k (beam_theory.h); nu only enters k.
  return bending + beam::shear_compliance(span, s.shear_coefficient(0.3), G, s.area());
}

namespace {

// Coarse facts about a series that starting values are scaled by.
struct SeriesScale {
  double u_max = 0;        // median largest crosshead displacement of a test (m)
  double f_max = 0;        // median largest force (N)
  double compliance = 0;   // median u_max / f_max at the shortest span (m/N)
  double E = 0;            // rough modulus from Eq. 6 with f_max / u_max (Pa)
  double depth = 0;        // median specimen depth (m)
  double max_strain = 0;   // largest surface strain reached (from u_max)
  double max_relative_deflection = 0;  // largest u / L
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

SeriesScale scale_of(const Series& s) {
  SeriesScale sc;
  std::vector<double> um, fm, cm, em, dm;
  double lmin = 1e9;
  for (const auto& t : s.tests) lmin = std::min(lmin, t.span_m);
  for (const auto& t : s.tests) {
    const auto& r = t.recording;
    double u = 0, f = 0;
    for (std::size_t i = 0; i < t.analysed; ++i) {
      u = std::max(u, r.displacement_m[i] - r.displacement_m[0]);
      f = std::max(f, r.force_N[i]);
    }
    if (u <= 0) continue;
    const Section& sec = s.specimens[t.specimen].section;
    um.push_back(u);
    sc.max_strain = std::max(sc.max_strain, midspan_surface_strain(u, sec.depth_m, t.span_m));
    sc.max_relative_deflection = std::max(sc.max_relative_deflection, u / t.span_m);
    if (f <= 0) continue;
    fm.push_back(f);
    if (t.span_m < 1.2 * lmin) cm.push_back(u / f);
    em.push_back(modulus_eq6(f / u, t.span_m, sec.second_moment()));
  }
  for (const auto& sp : s.specimens) dm.push_back(sp.section.depth_m);
  sc.u_max = median(um);
  sc.f_max = median(fm);
  sc.compliance = median(cm);
  sc.E = median(em);
  sc.depth = median(dm);
  return sc;
}

int specimens_with_several_spans(const Series& s) {
  int n = 0;
  for (const auto& list : s.tests_of_specimen) {
    std::set<long> spans;
    for (std::size_t j : list) spans.insert(std::lround(s.tests[j].span_m * 1e6));
    if (spans.size() >= 2) ++n;
  }
  return n;
}

bool has_segment(const Series& s, const std::string& kind) {
  for (const auto& t : s.tests)
    for (const auto& g : t.segments)
      if (g.kind == kind && g.end - g.begin >= 5) return true;
  return false;
}

int distinct_speeds(const Series& s) {
  std::set<long> v;
  for (const auto& t : s.tests) v.insert(std::lround(std::log(t.speed_m_per_s) * 20));  // 5 %
  return static_cast<int>(v.size());
}

// ---------------------------------------------------------------------------------------------

int distinct_indenters(const Series& s) {
  std::set<long> v;
  for (const auto& t : s.tests)
    if (t.indenter_diameter_m > 0) v.insert(std::lround(t.indenter_diameter_m * 1e5));  // 0.01 mm
  return static_cast<int>(v.size());
}

// Time scales of the data: the median sample interval and the longest analysed test (s).
void time_scales(const Series& s, double& dt_median, double& longest) {
  std::vector<double> dts;
  longest = 0;
  for (const auto& t : s.tests) {
    const auto& tm = t.recording.time_s;
    if (t.analysed < 2) continue;
    dts.push_back((tm[t.analysed - 1] - tm[0]) / static_cast<double>(t.analysed - 1));
    longest = std::max(longest, tm[t.analysed - 1] - tm[0]);
  }
  dt_median = std::max(1e-3, median(dts));
  longest = std::max(longest, 10 * dt_median);
}

// Poisson's ratio of the isotropic bound G <= E / (2 (1 + nu)) (the shear coefficient's nu too).
constexpr double kPoisson = 0.3;
constexpr double kIsotropicEoverG = 2 * (1 + kPoisson);
// Largest E/G accepted: published wheat-straw E/G is about 9-25 (field notes); 100 leaves a
// factor four.
constexpr double kMaxEoverG = 100;

std::string shear_design(const Series& s, bool& ok) {
  const int n = specimens_with_several_spans(s);
  ok = n > 0;
  if (!ok)
    return "not identifiable: no specimen is tested at two spans, so the shear compliance "
           "L/(4kGA) is absorbed into each specimen's E (one span cannot separate shear from "
           "modulus) and cannot be told from load_train_compliance; test one specimen at two or "
           "more spans";
  return "identified by the span dependence of each specimen's compliance (" + std::to_string(n) +
         " specimens at several spans); told from load_train_compliance by the L and 1/(G A) "
         "scaling of the extra compliance";
}

class ShearDeformation : public Mechanism {
 public:
  std::string id() const override { return "shear_deformation"; }
  std::string form() const override {
    return "one E/G for the series (G follows each specimen's E), Timoshenko L/(4 k G A), "
           "Cowper's k";
  }
  std::vector<ParameterSpec> parameters() const override {
    return {{"E_over_G", Transform::bounded, 1.0, 1.0, kIsotropicEoverG, kMaxEoverG,
             "G below the isotropic bound E/(2(1+nu)), nu = 0.3, and E/G at most 100 (published "
             "straw 9-25)"}};
  }
  std::string left_out() const override {
    return "transverse shear deformation of the beam: Euler-Bernoulli (Eq. 6) ignores the shear "
           "compliance L/(4 k G A) (Timoshenko, Cowper's k), large for an anisotropic straw of low G";
  }
  std::string signature() const override {
    return "the apparent Eq. 6 modulus of a specimen rises with the span: the extra compliance "
           "grows like L (not L^3) and scales with 1/(G A)";
  }
  std::vector<std::vector<double>> starts(const Series&) const override { return {{4.0}, {15.0}}; }
  Identifiability identifiability(const Series& s) const override {
    bool ok;
    std::string st = shear_design(s, ok);
    return {ok, st};
  }
  double shear_modulus(double E, const double* p) const override { return E / p[0]; }
};

class ShearDeformationOneG : public Mechanism {
 public:
  std::string id() const override { return "shear_deformation_one_G"; }
  std::string physics() const override { return "shear_deformation"; }
  std::string form() const override {
    return "one shear modulus G for the series (independent of each specimen's E), Timoshenko "
           "L/(4 k G A), Cowper's k";
  }
  std::vector<ParameterSpec> parameters() const override {
    return {{"shear_modulus_GPa", Transform::log_bounded, 1e-9, 1.0, 1e6, 1e11,
             "1 MPa to 100 GPa; and below the isotropic bound E_i/(2(1+nu)) of every specimen "
             "with E_i/G at most 100 (checked after the fit)"}};
  }
  std::string left_out() const override {
    return "transverse shear deformation of the beam with one shear modulus of the material: "
           "Euler-Bernoulli (Eq. 6) ignores the compliance L/(4 k G A)";
  }
  std::string signature() const override {
    return "the apparent Eq. 6 modulus rises with the span; the shear part of the compliance "
           "scales with 1/A alone (not with 1/E)";
  }
  std::vector<std::vector<double>> starts(const Series& s) const override {
    const double E = scale_of(s).E;
    return {{E / 4.0}, {E / 15.0}};
  }
  Identifiability identifiability(const Series& s) const override {
    bool ok;
    std::string st = shear_design(s, ok);
    return {ok, st};
  }
  std::string check(const double* p, const std::vector<double>& E) const override {
    const double lo = *std::max_element(E.begin(), E.end()) / kMaxEoverG;
    const double hi = *std::min_element(E.begin(), E.end()) / kIsotropicEoverG;
    char b[200];
    if (p[0] > hi) {
      std::snprintf(b, sizeof b, "G = %.3g GPa above the isotropic bound min E_i/(2(1+nu)) = %.3g GPa",
                    p[0] * 1e-9, hi * 1e-9);
      return b;
    }
    if (p[0] < lo) {
      std::snprintf(b, sizeof b, "G = %.3g GPa below max E_i/100 = %.3g GPa", p[0] * 1e-9, lo * 1e-9);
      return b;
    }
    return "";
  }
  double shear_modulus(double, const double* p) const override { return p[0]; }
};

class LoadTrainCompliance : public Mechanism {
 public:
  std::string id() const override { return "load_train_compliance"; }
  std::string form() const override { return "a linear spring c F in series"; }
  void configure(const Series& s) override { upper_ = std::max(1e-12, scale_of(s).compliance); }
  std::vector<ParameterSpec> parameters() const override {
    return {{"compliance_mm_per_N", Transform::bounded, 1e3, 1.0, 0.0, upper_,
             "positive and below the whole measured compliance at the shortest span"}};
  }
  std::string left_out() const override {
    return "the compliance of the machine and load train (frame, load cell, fixtures) in series "
           "with the specimen: the crosshead displacement is not the specimen's deflection";
  }
  std::string signature() const override {
    return "one extra compliance, the same for every specimen and span: stiff (short-span) tests "
           "read too soft by the most";
  }
  std::vector<std::vector<double>> starts(const Series&) const override {
    return {{0.01 * upper_}, {0.08 * upper_}};
  }
  Identifiability identifiability(const Series& s) const override {
    if (specimens_with_several_spans(s) == 0)
      return {false, "not identifiable: with one span per specimen a constant series compliance "
                     "is absorbed into each specimen's E and cannot be told from shear; test a "
                     "specimen at several spans or a stiff reference bar to measure the machine"};
    return {true, "identified by a constant (span- and specimen-independent) extra compliance"};
  }
  bool in_series() const override { return true; }
  double series_displacement(double F, const TestContext&, const double* p) const override {
    return p[0] * F;  // linear spring in series
  }

 private:
  double upper_ = 1e-3;
};

// A load train that stiffens with force (seating joints, a Hertzian seat in the fixture):
// x_c = c F_r (F/F_r)^n, n in [0.5, 1] (Hertz 2/3 .. linear), c the secant compliance at the
// series' median peak force F_r (c and n then nearly independent in the fit).  Like the linear
// spring it does not depend on the specimen, the span or the nose.
class LoadTrainPower : public Mechanism {
 public:
  std::string id() const override { return "load_train_compliance_power"; }
  std::string physics() const override { return "load_train_compliance"; }
  std::string form() const override {
    return "a spring stiffening with force in series, x = c F_r (F/F_r)^n, F_r the median peak force, "
           "n in [0.5, 1] (Hertz 2/3 .. linear)";
  }
  void configure(const Series& s) override {
    const SeriesScale sc = scale_of(s);
    upper_ = std::max(1e-12, sc.compliance);
    f_ref_ = std::max(1e-3, sc.f_max);
  }
  std::vector<ParameterSpec> parameters() const override {
    return {{"compliance_at_peak_force_mm_per_N", Transform::bounded, 1e3, 1.0, 0.0, upper_,
             "positive and below the whole measured compliance at the shortest span"},
            {"load_train_exponent", Transform::bounded, 1.0, 1.0, 0.5, 1.0,
             "a Hertzian seat 2/3, a linear spring 1"}};
  }
  std::string left_out() const override {
    return "the compliance of the machine and load train in series with the specimen, stiffening "
           "with force (seating joints and fixtures)";
  }
  std::string signature() const override {
    return "one extra compliance, the same for every specimen, span and nose, falling with force";
  }
  std::vector<std::vector<double>> starts(const Series&) const override {
    return {{0.03 * upper_, 0.8}, {0.08 * upper_, 2.0 / 3.0}};
  }
  Identifiability identifiability(const Series& s) const override {
    return LoadTrainCompliance().identifiability(s);
  }
  bool in_series() const override { return true; }
  double series_displacement(double F, const TestContext&, const double* p) const override {
    if (F <= 0) return 0;
    return p[0] * f_ref_ * std::pow(F / f_ref_, p[1]);
  }

 private:
  double upper_ = 1e-3, f_ref_ = 1;
};

// Local indentation: delta_c = h (D/D_ref) [(F/F_ref)(E_ref/E)(D_ref/D)^2]^n x nose-and-support
// factor, i.e. the power law delta_c = lambda D (F/(E D^2))^n of a contact whose stiffness scales
// with E and the section (Hertz: n = 2/3 for a point contact; flattening of a ring: n near 1),
// written with the indentation h at the reference force F_ref = 10 N, E_ref = 1 GPa, D_ref = 4 mm
// so that h and n are nearly independent in the fit.  The contacts: the nose carries F, each
// support F/2, and the midspan drops by the support's indentation, so delta_c = d_nose(F) +
// d_support(F/2), nose weight 1/(1 + 2^-n).  Each contact's size goes with the relative curvature
// 1/R* = 2/D_contact + 2/D of the steel cylinder and the straw.
constexpr double kIndentFref = 10.0, kIndentEref = 1e9, kIndentDref = 4e-3;
// The contact diameter at which h is defined (nose and supports); a diameter not recorded is taken as it.
constexpr double kIndentContactDref = 8e-3;

// Contact factor of one steel cylinder of diameter Dc on a straw of depth D, relative to Dc = 8 mm:
// the nose and the rollers cross the straw, so the contact is a point contact and its approach goes
// as Hertz's R*^(-1/3) (Johnson 1985, Eq. 4.23) whatever the exponent n of the wall's flattening.
double contact_radius_factor(double contact_diameter, double depth) {
  const double dc = contact_diameter > 0 ? contact_diameter : kIndentContactDref;
  return std::cbrt((1 / dc + 1 / depth) / (1 / kIndentContactDref + 1 / depth));
}

class LocalIndentation : public Mechanism {
 public:
  std::string id() const override { return "local_indentation"; }
  std::string form() const override {
    return "power law in force, delta_c = h (D/D_ref) [(F/F_ref)(E_ref/E)(D_ref/D)^2]^n [w g(D_nose) + "
           "(1 - w) g(D_support)], F_ref = 10 N, E_ref = 1 GPa, D_ref = 4 mm, exponent n in [0.5, 1.1] "
           "(Hertz 2/3, ring flattening near 1); nose weight w = 1/(1 + 2^-n) (supports at F/2), "
           "g(Dc) = [(1/Dc + 1/D)/(1/8 mm + 1/D)]^(1/3) (Hertz R*^(-1/3): nose and rollers cross the "
           "straw, a point contact; a diameter not recorded taken as 8 mm)";
  }
  void configure(const Series& s) override {
    nose_factor_.clear();
    support_factor_.clear();
    for (const auto& t : s.tests) {
      // The contacts' radius factors are constants of a test (its nose, supports and specimen D):
      // evaluated once, not per sample.
      const double depth = s.specimens[t.specimen].section.depth_m;
      nose_factor_.push_back(contact_radius_factor(t.indenter_diameter_m, depth));
      support_factor_.push_back(contact_radius_factor(t.support_diameter_m, depth));
    }
  }
  std::vector<ParameterSpec> parameters() const override {
    return {{"indentation_at_reference_mm", Transform::log_bounded, 1e3, 1.0, 1e-7, 2e-3,
             "between the encoder resolution (0.1 um) and 2 mm"},
            {"indentation_exponent", Transform::bounded, 1.0, 1.0, 0.5, 1.1,
             "Hertz point contact 2/3, line contact and ring flattening near 1"}};
  }
  std::string left_out() const override {
    return "local flattening of the cross-section under the nose and on the supports: a contact "
           "compliance that does not scale with the span, growing with the force as a power law";
  }
  std::string signature() const override {
    return "a force-dependent extra compliance, largest at short spans and small nose diameters, "
           "the same on loading and unloading; the curve stiffens with load";
  }
  std::vector<std::vector<double>> starts(const Series& s) const override {
    const SeriesScale sc = scale_of(s);
    return {{0.02 * sc.u_max * ref_factor(sc, 2.0 / 3.0), 2.0 / 3.0},
            {0.10 * sc.u_max * ref_factor(sc, 0.9), 0.9}};
  }
  Identifiability identifiability(const Series& s) const override {
    const int spans = specimens_with_several_spans(s), noses = distinct_indenters(s);
    if (spans == 0 && noses < 2)
      return {false, "not identifiable: with one span per specimen and one nose diameter a "
                     "force-dependent contact compliance has no signature of its own (any "
                     "curvature of the loading curve could be geometry, damage or nonlinear "
                     "elasticity); test a specimen at a second span or with a second nose diameter"};
    std::string st = "identified by a force-dependent compliance that does not scale with the span (" +
                     std::to_string(spans) + " specimens at several spans, " + std::to_string(noses) +
                     " nose diameters)";
    if (noses < 2)
      st += "; with one nose diameter it is told from a load train that stiffens with force only by "
            "its scaling with each specimen's E and D (weak): test with a second nose diameter (the "
            "contact compliance changes with the nose radius, a load train's does not)";
    return {true, st};
  }
  bool in_series() const override { return true; }
  double series_displacement(double F, const TestContext& c, const double* p) const override {
    if (F <= 0) return 0;
    const double n = p[1];
    const double q = F / kIndentFref * kIndentEref / contact_modulus(c.E) * std::pow(kIndentDref / c.depth, 2);
    const double w = 1 / (1 + std::pow(2.0, -n));
    const bool known = c.test < nose_factor_.size();  // else no diameters recorded (configure not called)
    const double contacts = w * (known ? nose_factor_[c.test] : contact_radius_factor(0.0, c.depth)) +
                            (1 - w) * (known ? support_factor_[c.test] : contact_radius_factor(0.0, c.depth));
    return p[0] * c.depth / kIndentDref * std::pow(q, n) * contacts;
  }

 protected:
  // The modulus the contact stiffness scales with: the specimen's E here.
  virtual double contact_modulus(double E) const { return E; }

 private:
  std::vector<double> nose_factor_, support_factor_;  // per test: contact_radius_factor of nose, supports
  // h / delta_c at the series' median peak force (to place the starts).
  static double ref_factor(const SeriesScale& sc, double n) {
    const double q = sc.f_max / kIndentFref * kIndentEref / sc.E * std::pow(kIndentDref / sc.depth, 2);
    return kIndentDref / sc.depth / std::pow(std::max(q, 1e-12), n);
  }
};

// The same contact with one contact modulus for the series (the wall's transverse stiffness, not
// each specimen's bending E): delta_c = h (D/D_ref) [(F/F_ref)(D_ref/D)^2]^n x the same nose and
// support factor (as one G against one E/G for shear).
class LocalIndentationOneModulus : public LocalIndentation {
 public:
  std::string id() const override { return "local_indentation_one_modulus"; }
  std::string physics() const override { return "local_indentation"; }
  std::string form() const override {
    return "power law in force with one contact modulus for the series (not scaling with each "
           "specimen's E), delta_c = h (D/D_ref) [(F/F_ref)(D_ref/D)^2]^n [w g(D_nose) + (1 - w) "
           "g(D_support)], as local_indentation";
  }

 protected:
  double contact_modulus(double) const override { return kIndentEref; }
};

class SeatingToe : public Mechanism {
 public:
  std::string id() const override { return "seating_toe"; }
  std::string form() const override { return "softplus contact x -> w ln(1 + e^(x/w))"; }
  void configure(const Series& s) override { upper_ = std::max(2e-7, 0.25 * scale_of(s).u_max); }
  std::vector<ParameterSpec> parameters() const override {
    return {{"toe_width_mm", Transform::log_bounded, 1e3, 1.0, 1e-7, upper_,
             "between the encoder resolution (0.1 um) and a quarter of the crosshead travel"}};
  }
  std::string left_out() const override {
    return "seating of the specimen on supports and nose at the start of loading (toe region, "
           "ASTM D790 toe compensation): contact is established over a finite displacement";
  }
  std::string signature() const override {
    return "a soft, curved start of each loading that becomes linear after a small displacement";
  }
  std::vector<std::vector<double>> starts(const Series& s) const override {
    const double u = scale_of(s).u_max;
    return {{0.005 * u}, {0.03 * u}};
  }
  Identifiability identifiability(const Series&) const override {
    return {true, "identified from the start of each loading; needs the recording to begin at a "
                  "preload below the toe"};
  }
  bool maps_contact() const override { return true; }
  double contact(double x, const double* p) const override {
    // Smooth ramp w ln(1 + e^(x/w)): full contact (slope 1) after a few toe widths.
    const double w = p[0], z = x / w;
    if (z > 35) return x;
    if (z < -35) return w * std::exp(z);
    return w * std::log1p(std::exp(z));
  }

 private:
  double upper_ = 1e-3;
};

constexpr double kDefaultStickFraction = 0.02;  // of a test's travel (support_friction)

class SupportFriction : public Mechanism {
 public:
  std::string id() const override { return "support_friction"; }
  std::string form() const override {
    return "end moments mu (F/2)(D/2) that reverse with the sliding direction: F = k delta / "
           "(1 - 1.5 mu (D/L) s), s = +1 loading, -1 unloading (Dahl-type reversal over 2 % of "
           "the travel)";
  }
  std::vector<ParameterSpec> parameters() const override {
    return {{"friction_coefficient", Transform::bounded, 1.0, 1.0, 0.0, 1.5,
             "a Coulomb friction coefficient in [0, 1.5]"}};
  }
  std::string left_out() const override {
    return "friction where the straw slides over the supports: the friction forces mu F/2 act at "
           "the lower fibre and put end moments on the beam that resist loading and aid unloading";
  }
  std::string signature() const override {
    return "hysteresis: loading stiffer than unloading by 3 mu D/L (larger at short spans), a "
           "force step at each reversal, no relaxation during holds";
  }
  std::vector<std::vector<double>> starts(const Series&) const override { return {{0.02}, {0.3}}; }
  Identifiability identifiability(const Series& s) const override {
    if (!has_segment(s, "unloading"))
      return {false, "not identifiable: without unloading, friction only stiffens the loading "
                     "curve and is absorbed into E; add an unloading (the reversal of the end "
                     "moments shows as hysteresis growing like mu D/L)"};
    std::string st = "identified by the loading-unloading hysteresis";
    if (!has_segment(s, "hold") && distinct_speeds(s) < 2)
      st += "; without a hold or a second speed it cannot be told from viscoelasticity";
    return {true, st};
  }
  double factor(double, const State& st, const TestContext& c, const double* p) const override {
    // Central deflection of a simply supported beam with end moments M = mu (F/2)(D/2):
    // delta = F L^3/(48EI) - M L^2/(8EI) = F L^3/(48EI) (1 - 1.5 mu D/L)  (superposition).
    const double r = 1.5 * p[0] * c.depth / c.span * st.slip;
    return 1.0 / std::max(0.05, 1.0 - r);
  }
  void advance(State& st, double delta, double, const TestContext& c, const double*) const override {
    // Direction of sliding reverses over a short stick displacement (Dahl-type first-order law).
    const double d = delta - st.delta;
    if (d == 0) return;
    const double a = std::min(1.0, std::abs(d) / c.slip_length);
    st.slip += ((d > 0 ? 1.0 : -1.0) - st.slip) * a;
  }
};

// The same end moments with the stick displacement of the reversal fitted: a contact that sticks
// longer (Mindlin's partial slip: the tangential stiffness of the support contacts) rounds the
// reversal over more of the travel.
class SupportFrictionStick : public SupportFriction {
 public:
  std::string id() const override { return "support_friction_stick"; }
  std::string physics() const override { return "support_friction"; }
  std::string form() const override {
    return "end moments mu (F/2)(D/2) reversing with the sliding direction, the reversal over a fitted "
           "stick displacement (a fraction of each test's travel)";
  }
  std::vector<ParameterSpec> parameters() const override {
    auto p = SupportFriction::parameters();
    p.push_back({"stick_fraction_of_travel", Transform::log_bounded, 1.0, 1.0, 0.002, 0.3,
                 "the reversal between 0.2 % and 30 % of the test's travel"});
    return p;
  }
  std::vector<std::vector<double>> starts(const Series&) const override { return {{0.05, 0.02}, {0.2, 0.06}}; }
  void advance(State& st, double delta, double, const TestContext& c, const double* p) const override {
    const double d = delta - st.delta;
    if (d == 0) return;
    const double slip = c.slip_length / kDefaultStickFraction * p[1];
    const double a = std::min(1.0, std::abs(d) / slip);
    st.slip += ((d > 0 ? 1.0 : -1.0) - st.slip) * a;
  }
};

class Viscoelasticity : public Mechanism {
 public:
  std::string id() const override { return "viscoelasticity"; }
  std::string form() const override {
    return "one Maxwell branch (standard linear solid), exact step update";
  }
  void configure(const Series& s) override {
    double dt, longest;
    time_scales(s, dt, longest);
    tau_lo_ = 3 * dt;
    tau_hi_ = std::max(2 * tau_lo_, longest);
  }
  std::vector<ParameterSpec> parameters() const override {
    return {{"branch_fraction", Transform::bounded, 1.0, 1.0, 0.0, 1.0,
             "a stiffness fraction in [0, 1]"},
            {"relaxation_time_s", Transform::log_bounded, 1.0, 1.0, tau_lo_, tau_hi_,
             "within the data's time scales: 3 sample intervals to the longest test"}};
  }
  std::string left_out() const override {
    return "viscoelasticity of the straw tissue: a Maxwell branch (stiffness fraction beta, "
           "relaxation time tau) in parallel with the elastic beam (standard linear solid)";
  }
  std::string signature() const override {
    return "force relaxes at constant displacement during holds, stiffness depends on the "
           "crosshead speed, loading-unloading hysteresis that closes on reloading";
  }
  std::vector<std::vector<double>> starts(const Series&) const override {
    auto t = [&](double v) { return std::clamp(v, 1.01 * tau_lo_, 0.99 * tau_hi_); };
    return {{0.01, t(std::sqrt(tau_lo_ * tau_hi_))}, {0.05, t(20.0)}};
  }
  Identifiability identifiability(const Series& s) const override {
    const bool hold = has_segment(s, "hold");
    const int speeds = distinct_speeds(s);
    if (!hold && speeds < 2)
      return {false, "not identifiable: without a hold or a second crosshead speed rate "
                     "dependence has no signature of its own (at one speed a relaxation time is "
                     "not determined and the branch is absorbed into E; hysteresis alone cannot "
                     "be told from friction or damage); add a hold at constant displacement or a "
                     "test at a second speed"};
    std::string st = "identified by";
    if (hold) st += " relaxation during holds";
    if (speeds >= 2) st += std::string(hold ? "," : "") + " rate dependence across " +
                           std::to_string(speeds) + " speeds";
    return {true, st};
  }
  double extra_force(const State& st) const override { return st.branch_force; }
  void advance(State& st, double delta, double dt, const TestContext& c,
               const double* p) const override {
    // Maxwell branch, exact for a constant deflection rate over the step:
    // f <- f e^(-dt/tau) + beta k (d delta / dt) tau (1 - e^(-dt/tau)).
    const double beta = p[0], tau = p[1], d = delta - st.delta;
    if (dt <= 0) {
      st.branch_force += beta * c.k * d;
      return;
    }
    const double e = std::exp(-dt / tau);
    st.branch_force = st.branch_force * e + beta * c.k * d * tau / dt * (1.0 - e);
  }

 private:
  double tau_lo_ = 0.1, tau_hi_ = 100;
};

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

class Damage : public Mechanism {
 public:
  std::string id() const override { return "damage"; }
  std::string form() const override {
    return "secant softening, d = 1 - exp(-((eps_max - eps_0)/eps_d)^2), unloading and "
           "reloading linear to the origin";
  }
  void configure(const Series& s) override { eps_ = std::max(1e-6, scale_of(s).max_strain); }
  std::vector<ParameterSpec> parameters() const override {
    return {{"onset_strain", Transform::bounded, 1.0, 1.0, 0.0, eps_,
             "within the strains the series reaches"},
            {"strain_scale", Transform::log_bounded, 1.0, 1.0, 0.02 * eps_, 20 * eps_,
             "0.02 to 20 times the largest strain reached"}};
  }
  std::string left_out() const override {
    return "damage of the tissue (cracking, cell-wall buckling): a permanent loss of stiffness "
           "d = 1 - exp(-((eps_max - eps_0)/eps_d)^2) driven by the largest surface strain reached";
  }
  std::string signature() const override {
    return "the loading curve softens beyond a strain, unloading and reloading follow a lower "
           "(secant) stiffness back to the origin (no hysteresis loop, unlike viscoelasticity), "
           "later tests of the same specimen are softer";
  }
  std::vector<std::vector<double>> starts(const Series&) const override {
    return {{0.3 * eps_, 1.0 * eps_}, {0.6 * eps_, 2.0 * eps_}};
  }
  Identifiability identifiability(const Series& s) const override {
    if (!has_segment(s, "unloading"))
      return {false, "not identifiable: monotone loading shows softening only, which damage, "
                     "plasticity, nonlinear elasticity and geometry all give; an unload-reload "
                     "cycle would tell (damage: unloading on a secant to the origin, reloading "
                     "on it up to the previous peak; plasticity: a permanent set; "
                     "viscoelasticity: a loop that closes)"};
    return {true, "identified by the permanent loss of stiffness on unloading and reloading"};
  }
  bool persists_between_tests() const override { return true; }
  double factor(double, const State& st, const TestContext&, const double* p) const override {
    const double z = std::max(0.0, st.max_strain - p[0]) / p[1];
    return std::exp(-z * z);  // 1 - d
  }
  void advance(State& st, double delta, double, const TestContext& c, const double*) const override {
    st.max_strain = std::max(st.max_strain, midspan_surface_strain(delta, c.depth, c.span));
  }

 protected:
  double eps_ = 0.01;
};

// The same secant damage with an exponential law d = 1 - exp(-(eps_max - eps_0)/eps_d): the
// stiffness loss starts with a finite slope at the threshold (exponential softening of continuum
// damage, Mazars 1986), where the Gaussian form starts flat; a kinked onset fitted with the Gaussian
// pulls its onset strain to 0 or leaves it undetermined.
class DamageExponential : public Damage {
 public:
  std::string id() const override { return "damage_exponential"; }
  std::string physics() const override { return "damage"; }
  std::string form() const override {
    return "secant softening with a threshold, d = 1 - exp(-(eps_max - eps_0)/eps_d), unloading and "
           "reloading linear to the origin";
  }
  std::string left_out() const override {
    return "damage of the tissue (cracking, cell-wall buckling) beyond a threshold strain: a permanent "
           "loss of stiffness d = 1 - exp(-(eps_max - eps_0)/eps_d) driven by the largest surface strain "
           "reached";
  }
  std::vector<std::vector<double>> starts(const Series&) const override {
    return {{0.3 * eps_, 5.0 * eps_}, {0.6 * eps_, 1.0 * eps_}};
  }
  double factor(double, const State& st, const TestContext&, const double* p) const override {
    return std::exp(-std::max(0.0, st.max_strain - p[0]) / p[1]);  // 1 - d
  }
};

}  // namespace

int nose_diameters(const Series& s) { return distinct_indenters(s); }

const std::vector<std::string>& mechanism_ids() {
  static const std::vector<std::string> ids{
      "shear_deformation", "shear_deformation_one_G", "local_indentation", "local_indentation_one_modulus",
      "load_train_compliance", "load_train_compliance_power", "seating_toe", "support_friction", "support_friction_stick", "viscoelasticity",
      "large_deflection", "damage", "damage_exponential"};
  return ids;
}

const std::vector<std::string>& physics_ids() {
  static const std::vector<std::string> ids{
      "shear_deformation", "local_indentation", "load_train_compliance", "seating_toe",
      "support_friction",  "viscoelasticity",   "large_deflection",      "damage"};
  return ids;
}

std::unique_ptr<Mechanism> make_mechanism(const std::string& id) {
  if (id == "shear_deformation") return std::make_unique<ShearDeformation>();
  if (id == "shear_deformation_one_G") return std::make_unique<ShearDeformationOneG>();
  if (id == "local_indentation") return std::make_unique<LocalIndentation>();
  if (id == "local_indentation_one_modulus") return std::make_unique<LocalIndentationOneModulus>();
  if (id == "load_train_compliance_power") return std::make_unique<LoadTrainPower>();
  if (id == "damage_exponential") return std::make_unique<DamageExponential>();
  if (id == "load_train_compliance") return std::make_unique<LoadTrainCompliance>();
  if (id == "seating_toe") return std::make_unique<SeatingToe>();
  if (id == "support_friction") return std::make_unique<SupportFriction>();
  if (id == "support_friction_stick") return std::make_unique<SupportFrictionStick>();
  if (id == "viscoelasticity") return std::make_unique<Viscoelasticity>();
  if (id == "large_deflection") return std::make_unique<LargeDeflection>();
  if (id == "damage") return std::make_unique<Damage>();
  std::string list;
  for (const auto& m : mechanism_ids()) list += (list.empty() ? "" : ", ") + m;
  throw std::invalid_argument("unknown mechanism '" + id + "' (known: " + list + ")");
}

// ---------------------------------------------------------------------------------------------

SeriesModel::SeriesModel(const Series& series, std::shared_ptr<const BeamSimulation> beam,
                         std::vector<std::string> ids)
    : series_(series), beam_(std::move(beam)), ids_(std::move(ids)) {
  for (const auto& sp : series_.specimens) names_.push_back("ln_E_GPa[" + sp.id + "]");
  for (const auto& t : series_.tests) names_.push_back("zero_offset_mm[" + t.id + "]");
  int contact = 0;
  for (const auto& id : ids_) {
    mech_.push_back(make_mechanism(id));
    mech_.back()->configure(series_);
    offsets_.push_back(names_.size());
    specs_.push_back(mech_.back()->parameters());
    for (const auto& p : specs_.back()) names_.push_back(id + "." + p.name);
    contact += mech_.back()->maps_contact();
  }
  if (contact > 1) throw std::invalid_argument("two mechanisms map the contact");
}

std::size_t SeriesModel::specimen_of_param(std::size_t p) const {
  const std::size_t ns = series_.specimens.size();
  if (p < ns) return p;
  if (p < ns + series_.tests.size()) return series_.tests[p - ns].specimen;
  return static_cast<std::size_t>(-1);
}

std::vector<double> SeriesModel::physical(const std::vector<double>& theta, std::size_t m) const {
  const auto& specs = specs_[m];
  std::vector<double> p(specs.size());
  for (std::size_t k = 0; k < specs.size(); ++k)
    p[k] = to_physical(specs[k], theta[offsets_[m] + k]);
  return p;
}

double SeriesModel::modulus(const std::vector<double>& theta, std::size_t i) const {
  return 1e9 * std::exp(theta[i]);
}

std::vector<double> SeriesModel::predict_test(const std::vector<double>& theta, std::size_t j,
                                              State& st) const {
  const TestInfo& t = series_.tests[j];
  const SpecimenInfo& sp = series_.specimens[t.specimen];
  const auto& u = t.recording.displacement_m;
  const auto& time = t.recording.time_s;
  const std::size_t n = t.analysed;
  std::vector<std::vector<double>> p(mech_.size());
  for (std::size_t m = 0; m < mech_.size(); ++m) p[m] = physical(theta, m);

  TestContext c;
  c.test = j;
  c.span = t.span_m;
  c.depth = sp.section.depth_m;
  c.area = sp.section.area();
  c.second_moment = sp.section.second_moment();
  c.E = modulus(theta, t.specimen);
  double G = 0;
  for (std::size_t m = 0; m < mech_.size(); ++m) {
    const double g = mech_[m]->shear_modulus(c.E, p[m].data());
    if (g > 0) G = g;
  }
  c.k = 1.0 / beam_->compliance(c.span, sp.section, c.E, G);
  double umax = 0;
  for (std::size_t i = 0; i < n; ++i) umax = std::max(umax, std::abs(u[i] - u[0]));
  c.slip_length = std::max(1e-7, kDefaultStickFraction * umax);

  const double u0 = 1e-3 * theta[offset_param(j)];
  const Mechanism* contact = nullptr;
  bool series_part = false;
  for (const auto& m : mech_) {
    if (m->maps_contact()) contact = m.get();
    series_part = series_part || m->in_series();
  }
  const double* pc = nullptr;
  for (std::size_t m = 0; m < mech_.size(); ++m)
    if (mech_[m].get() == contact) pc = p[m].data();

  auto force = [&](double delta, double dt, const State& from, State& to) {
    to = from;
    double f = 1.0, extra = 0.0;
    for (std::size_t m = 0; m < mech_.size(); ++m) mech_[m]->advance(to, delta, dt, c, p[m].data());
    for (std::size_t m = 0; m < mech_.size(); ++m) {
      f *= mech_[m]->factor(delta, to, c, p[m].data());
      extra += mech_[m]->extra_force(to);
    }
    to.delta = delta;
    return c.k * delta * f + extra;
  };
  auto series_disp = [&](double F) {
    double s = 0;
    const double Fp = std::max(0.0, F);
    for (std::size_t m = 0; m < mech_.size(); ++m)
      s += mech_[m]->series_displacement(Fp, c, p[m].data());
    return s;
  };

  std::vector<double> out(n);
  double ratio = 1.0;  // delta / x at the previous sample: the Newton start
  for (std::size_t i = 0; i < n; ++i) {
    const double xr = u[i] - u0;
    const double x = contact ? contact->contact(xr, pc) : std::max(0.0, xr);
    const double dt = i == 0 ? 0.0 : time[i] - time[i - 1];
    if (i == 0) st.delta = x;  // no history before the recording starts
    State next;
    double delta = x;
    double F = 0;
    if (!series_part || x <= 0) {
      F = force(delta, dt, st, next);
    } else {
      // Solve x = delta + series(F(delta)) for delta in [0, x]: safeguarded Newton.  A negative
      // series compliance (inside a fit only) moves the root above x: the upper bracket is then
      // widened, but only when a step needs it (a start above x, a step or bisection towards the
      // bound, a collapsed bracket), so the usual positive compliance costs no extra evaluation and
      // the iterates are the same as with the bracket widened first.
      double lo = 0, hi = x;
      bool hi_checked = false;
      auto widen_hi = [&] {
        if (hi_checked) return;
        State tmp;
        for (int k = 0; k < 20 && hi + series_disp(force(hi, dt, st, tmp)) - x < 0; ++k) hi *= 2;
        hi_checked = true;
      };
      if (ratio * x > hi) widen_hi();
      delta = std::clamp(ratio * x, 0.0, hi);
      bool evaluated_at_delta = false;  // F and next belong to the current delta
      for (int it = 0; it < 50; ++it) {
        F = force(delta, dt, st, next);
        evaluated_at_delta = true;
        const double g = delta + series_disp(F) - x;
        if (std::abs(g) < 1e-14 + 1e-11 * x) break;
        if (g < 0) lo = delta; else hi = delta, hi_checked = true;
        const double h = 1e-7 * x + 1e-15;
        State tmp;
        const double g2 = delta + h + series_disp(force(delta + h, dt, st, tmp)) - x;
        const double slope = (g2 - g) / h;
        double nd = slope > 0 ? delta - g / slope : std::numeric_limits<double>::quiet_NaN();
        if (!(nd > lo && nd < hi)) {
          widen_hi();
          if (!(nd > lo && nd < hi)) nd = 0.5 * (lo + hi);
        }
        delta = nd;
        evaluated_at_delta = false;
        if (hi - lo < 1e-15) {
          widen_hi();
          if (hi - lo < 1e-15) break;
        }
      }
      if (!evaluated_at_delta) F = force(delta, dt, st, next);
      if (x > 0) ratio = delta / x;
    }
    if (i == 0) next.branch_force = 0;  // relaxed under the preload
    st = next;
    out[i] = std::max(0.0, F);  // the specimen cannot pull on the nose
  }
  return out;
}

bool SeriesModel::history_across_tests() const {
  for (const auto& m : mech_)
    if (m->persists_between_tests()) return true;
  return false;
}

void SeriesModel::predict_specimen(const std::vector<double>& theta, std::size_t i,
                                   std::vector<std::vector<double>>& out) const {
  State carried;
  bool persist = false;
  for (const auto& m : mech_) persist = persist || m->persists_between_tests();
  for (std::size_t j : series_.tests_of_specimen[i]) {
    State st;
    if (persist) st.max_strain = carried.max_strain;
    out[j] = predict_test(theta, j, st);
    carried = st;
  }
}

std::vector<std::vector<double>> SeriesModel::predict(const std::vector<double>& theta) const {
  std::vector<std::vector<double>> out(series_.tests.size());
  for (std::size_t i = 0; i < series_.specimens.size(); ++i) predict_specimen(theta, i, out);
  return out;
}

}  // namespace straw::diagnosis
