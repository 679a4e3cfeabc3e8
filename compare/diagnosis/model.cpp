#include "model.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "bending_test.h"
#include "fem_reference/beam/beam_theory.h"

namespace straw::diagnosis {

double midspan_surface_strain(double delta, double depth, double span) {
  return 6.0 * depth * delta / (span * span);
}

double to_internal(const ParameterSpec& p, double v) {
  return p.transform == Transform::log ? std::log(v) : v * p.internal_scale;
}
double to_physical(const ParameterSpec& p, double v) {
  return p.transform == Transform::log ? std::exp(v) : v / p.internal_scale;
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
    if (u <= 0 || f <= 0) continue;
    um.push_back(u);
    fm.push_back(f);
    if (t.span_m < 1.2 * lmin) cm.push_back(u / f);
    const Section& sec = s.specimens[t.specimen].section;
    em.push_back(modulus_eq6(f / u, t.span_m, sec.second_moment()));
    sc.max_strain = std::max(sc.max_strain, midspan_surface_strain(u, sec.depth_m, t.span_m));
    sc.max_relative_deflection = std::max(sc.max_relative_deflection, u / t.span_m);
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

class ShearDeformation : public Mechanism {
 public:
  std::string id() const override { return "shear_deformation"; }
  std::vector<ParameterSpec> parameters() const override {
    return {{"E_over_G", Transform::identity, 1.0, 1.0, true}};
  }
  std::string left_out() const override {
    return "transverse shear deformation of the beam: Euler-Bernoulli (Eq. 6) ignores the shear "
           "compliance L/(4 k G A) (Timoshenko, Cowper's k), large for an anisotropic straw of low G";
  }
  std::string signature() const override {
    return "the apparent Eq. 6 modulus of a specimen rises with the span: the extra compliance "
           "grows like L (not L^3) and scales with 1/(G A)";
  }
  std::vector<std::vector<double>> starts(const Series&) const override {
    return {{0.0}, {10.0}};
  }
  Identifiability identifiability(const Series& s) const override {
    if (specimens_with_several_spans(s) == 0)
      return {false, "not identifiable: no specimen is tested at two spans, so the shear "
                     "compliance L/(4kGA) is absorbed into each specimen's E (one span cannot "
                     "separate shear from modulus); test one specimen at two or more spans"};
    return {true, "identified by the span dependence of each specimen's compliance (" +
                      std::to_string(specimens_with_several_spans(s)) +
                      " specimens at several spans); told from load_train_compliance by the L and "
                      "1/(E A) scaling of the extra compliance"};
  }
  double shear_modulus(double E, const double* p) const override {
    return p[0] == 0 ? 0.0 : E / p[0];  // negative only inside the fit (then not named)
  }
};

class LoadTrainCompliance : public Mechanism {
 public:
  std::string id() const override { return "load_train_compliance"; }
  std::vector<ParameterSpec> parameters() const override {
    return {{"compliance_mm_per_N", Transform::identity, 1e3, 1e6, true}};
  }
  std::string left_out() const override {
    return "the compliance of the machine and load train (frame, load cell, fixtures) in series "
           "with the specimen: the crosshead displacement is not the specimen's deflection";
  }
  std::string signature() const override {
    return "one extra compliance, the same for every specimen and span: stiff (short-span) tests "
           "read too soft by the most";
  }
  std::vector<std::vector<double>> starts(const Series& s) const override {
    const double c = scale_of(s).compliance * 1e6;
    return {{0.0}, {0.08 * c}};
  }
  Identifiability identifiability(const Series& s) const override {
    if (specimens_with_several_spans(s) == 0)
      return {false, "not identifiable: with one span per specimen a constant series compliance "
                     "is absorbed into each specimen's E; test a specimen at several spans or a "
                     "stiff reference bar to measure the machine"};
    return {true, "identified by a constant (span- and specimen-independent) extra compliance"};
  }
  bool in_series() const override { return true; }
  double series_displacement(double F, const TestContext&, const double* p) const override {
    return p[0] * F;  // linear spring in series
  }
};

class LocalIndentation : public Mechanism {
 public:
  std::string id() const override { return "local_indentation"; }
  std::vector<ParameterSpec> parameters() const override {
    return {{"indentation_coefficient", Transform::identity, 1.0, 1.0, true}};
  }
  std::string left_out() const override {
    return "local flattening of the cross-section under the nose and on the supports: a contact "
           "compliance that does not scale with the span (delta_c = lambda D (F/(E D^2))^(2/3), "
           "Hertz-type exponent)";
  }
  std::string signature() const override {
    return "a force-dependent extra compliance, largest at low load and at short spans, the same "
           "on loading and unloading; the curve stiffens with load";
  }
  std::vector<std::vector<double>> starts(const Series& s) const override {
    const SeriesScale sc = scale_of(s);
    // lambda giving 2 % and 10 % of the crosshead displacement at the median peak force.
    const double unit = sc.depth * std::cbrt(std::pow(sc.f_max / (sc.E * sc.depth * sc.depth), 2));
    return {{0.0}, {0.1 * sc.u_max / unit}};
  }
  Identifiability identifiability(const Series& s) const override {
    std::string st = "identified by the curvature of the loading curves (force-dependent "
                     "compliance)";
    if (specimens_with_several_spans(s) == 0)
      st += "; with one span per specimen it is separated from large_deflection only by the "
            "shape of the curve; tests at two spans (force vs deflection/span scaling) separate "
            "them";
    return {true, st};
  }
  bool in_series() const override { return true; }
  double series_displacement(double F, const TestContext& c, const double* p) const override {
    if (F <= 0) return 0;  // p[0] < 0 occurs only inside the fit (then not named)
    const double q = F / (c.E * c.depth * c.depth);
    return p[0] * c.depth * std::cbrt(q * q);
  }
};

class SeatingToe : public Mechanism {
 public:
  std::string id() const override { return "seating_toe"; }
  std::vector<ParameterSpec> parameters() const override {
    return {{"toe_width_mm", Transform::log, 1e3}};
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
    return {{std::log(0.005 * u)}, {std::log(0.03 * u)}};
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
};

class SupportFriction : public Mechanism {
 public:
  std::string id() const override { return "support_friction"; }
  std::vector<ParameterSpec> parameters() const override {
    return {{"friction_coefficient", Transform::identity, 1.0, 1.0, true}};
  }
  std::string left_out() const override {
    return "friction where the straw slides over the supports: the friction forces mu F/2 act at "
           "the lower fibre and put end moments on the beam that resist loading and aid unloading";
  }
  std::string signature() const override {
    return "hysteresis: loading stiffer than unloading by 3 mu D/L, a force step at each reversal, "
           "no relaxation during holds";
  }
  std::vector<std::vector<double>> starts(const Series&) const override {
    return {{0.0}, {0.3}};
  }
  Identifiability identifiability(const Series& s) const override {
    if (!has_segment(s, "unloading"))
      return {false, "not identifiable: without unloading, friction only stiffens the loading "
                     "curve and is absorbed into E; add an unloading"};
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

class Viscoelasticity : public Mechanism {
 public:
  std::string id() const override { return "viscoelasticity"; }
  std::vector<ParameterSpec> parameters() const override {
    return {{"branch_fraction", Transform::identity, 1.0, 1.0, true},
            {"relaxation_time_s", Transform::log, 1.0}};
  }
  std::string left_out() const override {
    return "viscoelasticity of the straw tissue: a Maxwell branch (stiffness fraction beta, "
           "relaxation time tau) in parallel with the elastic beam (standard linear solid)";
  }
  std::string signature() const override {
    return "force relaxes at constant displacement during holds, stiffness depends on the "
           "crosshead speed, loading-unloading hysteresis";
  }
  std::vector<std::vector<double>> starts(const Series&) const override {
    return {{0.0, std::log(3.0)}, {0.05, std::log(20.0)}};
  }
  Identifiability identifiability(const Series& s) const override {
    const bool hold = has_segment(s, "hold"), unload = has_segment(s, "unloading");
    const int speeds = distinct_speeds(s);
    if (!hold && !unload && speeds < 2)
      return {false, "not identifiable: a single speed of monotone loading cannot reveal rate "
                     "dependence (it is absorbed into E); add a hold, an unloading or a second "
                     "speed"};
    std::string st = "identified by";
    if (hold) st += " relaxation during holds";
    if (speeds >= 2) st += std::string(hold ? "," : "") + " rate dependence across " +
                           std::to_string(speeds) + " speeds";
    if (!hold && speeds < 2)
      st += " hysteresis only (no hold, one speed): not separable from support_friction";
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
};

class LargeDeflection : public Mechanism {
 public:
  std::string id() const override { return "large_deflection"; }
  std::vector<ParameterSpec> parameters() const override {
    return {{"large_deflection_coefficient", Transform::identity, 1.0}};
  }
  std::string left_out() const override {
    return "geometric nonlinearity of the deflected beam (rotation of the reactions, the ends "
           "sliding over the supports): F = k delta (1 + c (delta/L)^2)";
  }
  std::string signature() const override {
    return "a reversible curvature of the force-deflection curve that grows with (delta/L)^2, "
           "i.e. with the deflection relative to the span, not with the force";
  }
  std::vector<std::vector<double>> starts(const Series&) const override { return {{0.0}, {-4.0}}; }
  Identifiability identifiability(const Series& s) const override {
    const double r = scale_of(s).max_relative_deflection;
    if (r < 0.01)
      return {false, "not identifiable: deflections stay below 1 % of the span, where the "
                     "(delta/L)^2 correction is below the noise; test to larger deflection"};
    std::string st = "identified by curvature growing with deflection/span (largest " +
                     std::to_string(r) + ")";
    if (specimens_with_several_spans(s) == 0)
      st += "; with one span per specimen not cleanly separable from local_indentation";
    return {true, st};
  }
  double factor(double delta, const State&, const TestContext& c, const double* p) const override {
    const double r = delta / c.span;
    return 1.0 + p[0] * r * r;
  }
};

class Damage : public Mechanism {
 public:
  std::string id() const override { return "damage"; }
  std::vector<ParameterSpec> parameters() const override {
    return {{"onset_strain", Transform::log, 1.0}, {"strain_scale", Transform::log, 1.0}};
  }
  std::string left_out() const override {
    return "damage of the tissue (cracking, cell-wall buckling): a permanent loss of stiffness "
           "d = 1 - exp(-((eps_max - eps_0)/eps_d)^2) driven by the largest surface strain reached";
  }
  std::string signature() const override {
    return "the loading curve softens beyond a strain, unloading and reloading follow a lower "
           "(secant) stiffness, and later tests of the same specimen are softer";
  }
  std::vector<std::vector<double>> starts(const Series& s) const override {
    const double e = std::max(1e-6, scale_of(s).max_strain);
    return {{std::log(0.3 * e), std::log(1.0 * e)}, {std::log(0.6 * e), std::log(2.0 * e)}};
  }
  Identifiability identifiability(const Series& s) const override {
    if (!has_segment(s, "unloading"))
      return {true, "testable as softening of monotone loading only: without unloading it cannot "
                    "be told from plasticity or nonlinear elasticity; unload-reload cycles would"};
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
};

}  // namespace

const std::vector<std::string>& mechanism_ids() {
  static const std::vector<std::string> ids{
      "shear_deformation", "local_indentation", "load_train_compliance", "seating_toe",
      "support_friction",  "viscoelasticity",   "large_deflection",      "damage"};
  return ids;
}

std::unique_ptr<Mechanism> make_mechanism(const std::string& id) {
  if (id == "shear_deformation") return std::make_unique<ShearDeformation>();
  if (id == "local_indentation") return std::make_unique<LocalIndentation>();
  if (id == "load_train_compliance") return std::make_unique<LoadTrainCompliance>();
  if (id == "seating_toe") return std::make_unique<SeatingToe>();
  if (id == "support_friction") return std::make_unique<SupportFriction>();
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
    offsets_.push_back(names_.size());
    for (const auto& p : mech_.back()->parameters()) names_.push_back(id + "." + p.name);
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
  const auto specs = mech_[m]->parameters();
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
  c.slip_length = std::max(1e-7, 0.02 * umax);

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
      // Solve x = delta + series(F(delta)) for delta in [0, x]: safeguarded Newton.
      double lo = 0, hi = x;
      {
        // A negative series compliance (inside a fit only) moves the root above x.
        State tmp;
        for (int k = 0; k < 20 && hi + series_disp(force(hi, dt, st, tmp)) - x < 0; ++k) hi *= 2;
      }
      delta = std::clamp(ratio * x, 0.0, hi);
      for (int it = 0; it < 50; ++it) {
        F = force(delta, dt, st, next);
        const double g = delta + series_disp(F) - x;
        if (std::abs(g) < 1e-14 + 1e-11 * x) break;
        if (g < 0) lo = delta; else hi = delta;
        const double h = 1e-7 * x + 1e-15;
        State tmp;
        const double g2 = delta + h + series_disp(force(delta + h, dt, st, tmp)) - x;
        const double slope = (g2 - g) / h;
        double nd = slope > 0 ? delta - g / slope : 0.5 * (lo + hi);
        if (!(nd > lo && nd < hi)) nd = 0.5 * (lo + hi);
        delta = nd;
        if (hi - lo < 1e-15) break;
      }
      F = force(delta, dt, st, next);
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
