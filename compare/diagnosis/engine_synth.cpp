#include "compare/diagnosis/engine_synth.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "compare/diagnosis/engine.h"
#include "fem_reference/beam/beam_theory.h"
#include "compare/diagnosis/model.h"

namespace straw::diagnosis {

const std::vector<std::string>& engine_truth_classes() {
  static const std::vector<std::string> c{"null",           "shear_deformation",     "local_indentation",
                                          "support_friction", "load_train_compliance", "viscoelasticity",
                                          "damage"};
  return c;
}

namespace {

bool is_dem_class(const std::string& m) {
  return m == "shear_deformation" || m == "local_indentation" || m == "support_friction";
}

// What a test's forward model carries from one sample (and one test of a specimen) to the next.
struct TruthState {
  double delta = 0, max_strain = 0, q1 = 0, q2 = 0;
};

struct Truth {
  std::string mechanism;
  // DEM classes: the physics switched on; load train: c (m/N); VE: beta1, tau1, beta2, tau2; damage: a, eps0.
  DemPhysics physics;
  double c = 0, F0 = 20.0;
  double beta1 = 0, tau1 = 1, beta2 = 0, tau2 = 1;
  double a = 0, eps0 = 1;
};

// The forward model of one test: force at every sample for zero offset u0 (crosshead u = x + u0).
std::vector<double> forces(const Truth& tr, const TestInfo& t, const Section& sec, double E, double u0,
                           const EngineCurve* on, const EngineCurve* off, bool raw, TruthState& st) {
  const auto& r = t.recording;
  const std::size_t n = t.analysed;
  const double k = 1.0 / beam::bending_compliance(t.span_m, E, sec.second_moment());  // Eq. 6
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = std::max(0.0, r.displacement_m[i] - u0);
  std::vector<double> F(n, 0.0);
  if (on) {
    const std::vector<double> Fon = force_history(*on, x);
    if (raw) return Fon;
    const std::vector<double> Foff = force_history(*off, x);
    // Scale from the DEM baseline's secant stiffness at its peak to Euler-Bernoulli's.
    const std::size_t p = off->unloading_from > 0 ? off->unloading_from - 1 : 0;
    const double k_dem = off->force_N[p] / off->travel_m[p];
    for (std::size_t i = 0; i < n; ++i) F[i] = std::max(0.0, k * x[i] + k / k_dem * (Fon[i] - Foff[i]));
    return F;
  }
  const double thickness = sec.depth_m;
  for (std::size_t i = 0; i < n; ++i) {
    const double dt = i > 0 ? r.time_s[i] - r.time_s[i - 1] : 0.0;
    double f = k * x[i];
    if (tr.mechanism == "load_train_compliance") {
      // x = F / k + c F / (1 + F / F0): increasing in F; bisection.
      double lo = 0, hi = k * x[i] + 1e-9;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (mid / k + tr.c * mid / (1 + mid / tr.F0) > x[i] ? hi : lo) = mid;
      }
      f = 0.5 * (lo + hi);
    } else if (tr.mechanism == "viscoelasticity") {
      // Two Maxwell branches of stiffness beta_b k beside k (1 - beta1 - beta2); exact for a linear
      // deflection ramp over the step.
      const double dd = x[i] - st.delta;
      auto branch = [&](double q, double beta, double tau) {
        if (dt <= 0) return q + beta * k * dd;
        const double e = std::exp(-dt / tau);
        return q * e + beta * k * dd * tau / dt * (1 - e);
      };
      st.q1 = branch(st.q1, tr.beta1, tr.tau1);
      st.q2 = branch(st.q2, tr.beta2, tr.tau2);
      f = k * (1 - tr.beta1 - tr.beta2) * x[i] + st.q1 + st.q2;
    } else if (tr.mechanism == "damage") {
      const double eps = midspan_surface_strain(x[i], thickness, t.span_m);
      st.max_strain = std::max(st.max_strain, eps);
      const double d = std::min(0.5, tr.a * std::max(0.0, st.max_strain / tr.eps0 - 1));
      f = k * (1 - d) * x[i];
    }
    st.delta = x[i];
    F[i] = std::max(0.0, f);
  }
  return F;
}

// The engine-truth series (true geometry): four tests per specimen, forces still zero.
Series engine_planned_series(const EngineSynthOptions& o, double eps_max, SynthRng& rng,
                             std::vector<double>& E_true) {
  const double length = 81e-3;
  Series ts;
  ts.name = "engine-truth";
  add_random_specimens(o.specimens, length, rng, ts, E_true);
  ts.tests_of_specimen.resize(o.specimens);
  // The 30 mm test again with a 4 mm nose: on one specimen at one span, only the nose differs,
  // which tells a contact compliance (it grows as the nose radius shrinks) from a load-train
  // spring (it does not depend on the nose), as the three spans tell both from shear.
  struct Plan { double span, speed_mm_min, strain, nose; bool hold; };
  const std::vector<Plan> plans{{30e-3, 2, 0.5, 8e-3, false}, {60e-3, 20, 0.75, 8e-3, true},
                                {45e-3, 10, 1.0, 8e-3, false}, {30e-3, 5, 0.5, 4e-3, false}};
  for (int i = 0; i < o.specimens; ++i) {
    const auto& sp = ts.specimens[i];
    for (const auto& pl : plans) {
      TestInfo t;
      t.specimen = static_cast<std::size_t>(i);
      t.span_m = pl.span;
      t.indenter_diameter_m = pl.nose;
      t.speed_m_per_s = pl.speed_mm_min * 1e-3 / 60;
      t.protocol = pl.hold ? "load-hold-unload" : "load-unload";
      t.id = sp.id + "_L" + std::to_string(static_cast<int>(std::lround(pl.span * 1e3))) + "_N" +
             std::to_string(static_cast<int>(std::lround(pl.nose * 1e3)));
      t.file = t.id + ".csv";
      const double peak = pl.strain * eps_max * pl.span * pl.span / (6 * sp.section.depth_m);
      std::vector<Waypoint> path{{peak}};
      if (pl.hold) path.push_back({peak, 30.0});
      path.push_back({0.05 * peak});
      sample_history(path, t.speed_m_per_s, o.sample_rate_hz, t.recording);
      t.recording.force_N.assign(t.recording.size(), 0.0);
      t.analysed = t.recording.size();
      t.segments = detect_segments(t.recording.time_s, t.recording.displacement_m, t.analysed);
      ts.tests_of_specimen[i].push_back(ts.tests.size());
      ts.tests.push_back(std::move(t));
    }
  }
  return ts;
}

// The concealed truth at a magnitude position m drawn here; its parameters as reported in `params`.
Truth engine_truth(const EngineSynthOptions& o, double eps_max, SynthRng& rng, double& m,
                   nlohmann::json& params) {
  Truth tr;
  tr.mechanism = o.mechanism;
  const Section median{4.34e-3, 4.34e-3, 0.42e-3};
  const double C30 = 0.03 * 0.03 * 0.03 / (48 * 2e9 * median.second_moment());
  m = rng.uniform(0, 1);
  if (o.mechanism == "shear_deformation") {
    tr.physics.E_over_G = 4 + 8 * m;
    params["E_over_G"] = tr.physics.E_over_G;
  } else if (o.mechanism == "local_indentation") {
    tr.physics.contact_G_Pa = std::exp(std::log(1e9) + m * (std::log(100e6) - std::log(1e9)));
    params["contact_shear_modulus_MPa"] = tr.physics.contact_G_Pa * 1e-6;
  } else if (o.mechanism == "support_friction") {
    tr.physics.friction = 0.05 + 0.2 * m;
    params["straw_steel_friction"] = tr.physics.friction;
  } else if (o.mechanism == "load_train_compliance") {
    tr.c = (0.03 + 0.07 * m) * C30;
    params["compliance_mm_per_N"] = tr.c * 1e3;
    params["stiffening_force_N"] = tr.F0;
  } else if (o.mechanism == "viscoelasticity") {
    tr.beta1 = 0.02 + 0.03 * m;
    tr.tau1 = rng.uniform(1, 4);
    tr.beta2 = 0.02 + 0.03 * rng.uniform(0, 1);
    tr.tau2 = rng.uniform(20, 60);
    params = {{"beta1", tr.beta1}, {"tau1_s", tr.tau1}, {"beta2", tr.beta2}, {"tau2_s", tr.tau2}};
  } else if (o.mechanism == "damage") {
    tr.eps0 = rng.uniform(0.4, 0.6) * eps_max;
    const double loss = 0.03 + 0.07 * m;  // stiffness loss at the largest strain
    tr.a = loss / (eps_max / tr.eps0 - 1);
    params = {{"a", tr.a}, {"eps0", tr.eps0}, {"loss_at_max_strain", loss}};
  }
  return tr;
}

// DEM classes: a load-unload run per test with the physics on and one with it off.
struct EngineRuns {
  std::unique_ptr<DemStraw> dem;  // null: not a DEM class
  std::vector<EngineCurve> on, off;
};

EngineRuns run_engine(const EngineSynthOptions& o, const Truth& tr, const Series& ts,
                      const std::vector<double>& E_true) {
  EngineRuns runs;
  std::unique_ptr<DemStraw>& dem = runs.dem;
  std::vector<EngineCurve>& on = runs.on;
  std::vector<EngineCurve>& off = runs.off;
  on.resize(ts.tests.size());
  off.resize(ts.tests.size());
  if (is_dem_class(o.mechanism)) {
    if (o.dem_case.empty()) throw std::invalid_argument("engine-truth generator: no DEM case for class " + o.mechanism);
    dem = std::make_unique<DemStraw>(o.dem_case);
    for (std::size_t j = 0; j < ts.tests.size(); ++j) {
      const TestInfo& t = ts.tests[j];
      const double umax = *std::max_element(t.recording.displacement_m.begin(), t.recording.displacement_m.end());
      const Section& sec = ts.specimens[t.specimen].section;
      // To the test's peak travel (so that the unloading is the engine's own, not a branch scaled
      // to another peak); the preload's offset estimated with Eq. 6 at the largest preload.
      const double travel = umax + 0.15 * beam::bending_compliance(t.span_m, E_true[t.specimen], sec.second_moment());
      on[j] = dem->run(t.span_m, t.indenter_diameter_m, sec, E_true[t.specimen], tr.physics, travel);
      off[j] = dem->run(t.span_m, t.indenter_diameter_m, sec, E_true[t.specimen], DemPhysics{}, travel);
    }
  }
  return runs;
}

// Zero offsets: the crosshead is zeroed at a preload of 0.05-0.15 N (bisection on u0); the
// recordings' forces from the truth with the offsets found.  Returns the preloads.
nlohmann::json zero_engine_series_at_preload(const EngineSynthOptions& o, const Truth& tr,
                                             const EngineRuns& runs, const std::vector<double>& E_true,
                                             Series& ts, SynthRng& rng) {
  nlohmann::json preloads = nlohmann::json::array();
  for (int i = 0; i < o.specimens; ++i) {
    TruthState carried;
    for (std::size_t j : ts.tests_of_specimen[i]) {
      TestInfo& t = ts.tests[j];
      const Section& sec = ts.specimens[i].section;
      const EngineCurve* pon = runs.dem ? &runs.on[j] : nullptr;
      const EngineCurve* poff = runs.dem ? &runs.off[j] : nullptr;
      const double pre = rng.uniform(0.05, 0.15);
      const std::size_t n = t.analysed;
      t.analysed = 1;
      double lo = -2e-3, hi = 0.0;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        TruthState st = carried;
        (forces(tr, t, sec, E_true[i], mid, pon, poff, o.raw_engine, st)[0] > pre ? lo : hi) = mid;
      }
      t.analysed = n;
      TruthState st = carried;
      t.recording.force_N = forces(tr, t, sec, E_true[i], 0.5 * (lo + hi), pon, poff, o.raw_engine, st);
      carried.max_strain = st.max_strain;
      preloads.push_back(pre);
    }
  }
  return preloads;
}

}  // namespace

SynthSeries synthesize_from_engines(const EngineSynthOptions& o) {
  const auto& classes = engine_truth_classes();
  if (std::find(classes.begin(), classes.end(), o.mechanism) == classes.end())
    throw std::invalid_argument("engine-truth generator: unknown class '" + o.mechanism + "'");
  SynthRng rng(o.seed);
  const double eps_max = 0.015;
  std::vector<double> E_true;
  Series ts = engine_planned_series(o, eps_max, rng, E_true);
  double m = 0;
  nlohmann::json params = nlohmann::json::object();
  const Truth tr = engine_truth(o, eps_max, rng, m, params);

  // Every class: the rig's support contacts as recorded (the rounded inner edges the straw rests
  // on, from the DEM case when there is one; otherwise not recorded).
  if (!o.dem_case.empty()) {
    const double support = DemStraw(o.dem_case).support_contact_diameter_m();
    for (auto& t : ts.tests) t.support_diameter_m = support;
  }

  const EngineRuns runs = run_engine(o, tr, ts, E_true);
  const std::unique_ptr<DemStraw>& dem = runs.dem;
  const nlohmann::json preloads = zero_engine_series_at_preload(o, tr, runs, E_true, ts, rng);
  for (auto& t : ts.tests) add_load_cell_noise(t.recording, rng);

  SynthSeries out;
  out.series = ts;
  out.series.name = "engine-truth-" + o.mechanism + "-" + std::to_string(o.seed);
  out.series.material = "synthetic wheat straw";
  out.series.note = "generated from the suite's engines / independent forms (seed " + std::to_string(o.seed) +
                    "); the truth is in truth.json";
  const nlohmann::json E = measure_sections(out.series, E_true, rng);
  out.truth = {{"mechanism", o.mechanism},
               {"generator", o.raw_engine ? "engines (raw DEM force)" : "engines"},
               {"magnitude", m},
               {"parameters", params},
               {"seed", o.seed},
               {"E_true_GPa", E},
               {"preload_N", preloads},
               {"dem_runs", dem ? dem->runs() : 0},
               {"dem_seconds", dem ? dem->seconds() : 0.0}};
  if (dem) out.truth["dem_case"] = o.dem_case;
  return out;
}

}  // namespace straw::diagnosis
