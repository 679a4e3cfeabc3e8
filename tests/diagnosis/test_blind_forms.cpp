// An independent blind check: series written from functional forms that are NOT the catalogue's
// (compare/diagnosis/mechanisms/), with the design each physics needs, and the same load-cell realism as the synthetic
// generator (preload, AR(1) noise, quantisation).  The forward model here is its own code:
//   shear      one G for the series, thin-walled shear coefficient 2(1+nu)/(4+3nu) (not Cowper's
//              for the actual wall), every specimen at three spans
//   indentation  Hertz-type delta_c = C F^(2/3) with one C for all specimens (no E or D scaling);
//              once at one span (the design cannot show it: nothing may be named) and once at two
//   friction   end moments reversing linearly over 1 % of the travel (catalogue: first-order Dahl
//              over 2 %), load-unload at two spans
//   damage     d = a (eps_max/eps_0 - 1), capped (catalogue: Gaussian in eps_max - eps_0), cycles
//              to growing peaks at one span and speed, secant unloading to the origin
//   viscoelasticity  two Prony branches (2 s and 40 s), implicit-Euler update, a hold, two speeds;
//              and once at one speed without a hold (the design cannot show it: nothing named)
//   load train  a stiffening spring c F / (1 + F/F_c)  (catalogue: linear), several spans
//   seating toe  quadratic toe x^2/(2w) up to w, then x - w/2 (catalogue: softplus)
//   null       twice
// The expected answer is the physics (or nothing, where the design cannot reveal it).
// STRAW_BLIND_FORMS_OUT=DIR keeps the series (to diagnose them with another build).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <iostream>

#include "compare/diagnosis/diagnose.h"
#include "compare/diagnosis/synth.h"
#include "fem_reference/beam/beam_theory.h"

using namespace straw::diagnosis;
namespace fs = std::filesystem;

namespace {

struct Rng {
  explicit Rng(unsigned long s) : r(gsl_rng_alloc(gsl_rng_mt19937)) { gsl_rng_set(r, s); }
  ~Rng() { gsl_rng_free(r); }
  double u(double a, double b) { return a + (b - a) * gsl_rng_uniform(r); }
  double n(double sd) { return gsl_ran_gaussian(r, sd); }
  gsl_rng* r;
};

struct PlanTest {
  double span, speed_mm_min, strain;  // target peak surface strain (fraction of 1.5 %)
  std::vector<std::pair<double, double>> path;  // (fraction of peak, hold s): hold when > 0
};

// The physics of one case: force from the beam deflection history of one test.
struct Physics {
  // Extra series displacement at force F (load train, indentation); 0 by default.
  std::function<double(double F)> series = [](double) { return 0.0; };
  // Contact mapping of the crosshead travel beyond the zero point.
  std::function<double(double x)> contact = [](double x) { return std::max(0.0, x); };
  // Force from deflection delta, its step d_delta, dt, beam stiffness k, depth, span; may keep state.
  std::function<double(double delta, double dd, double dt, double k, double D, double L, double travel)> force;
  std::function<void()> reset_test = [] {};
  std::function<void()> reset_specimen = [] {};
  bool shear_one_G = false;
  double G = 0;
};

struct Case {
  std::string name, expected;  // expected: physics id or "none"
  std::vector<PlanTest> plan;
  int specimens = 4;
  std::function<Physics()> make;
};

double beam_k(double E, double G, double L, double D, double t) {
  const straw::beam::TubeSection sec{D, t};
  const double I = sec.second_moment(), A = sec.area();
  double C = L * L * L / (48 * E * I);
  if (G > 0) C += L / (4 * (2 * 1.3 / (4 + 3 * 0.3)) * G * A);  // thin-walled tube k
  return 1 / C;
}

SynthSeries make_case(const Case& c, unsigned long seed) {
  Rng rng(seed);
  SynthSeries out;
  Series& s = out.series;
  s.name = "blind-forms-" + c.name;
  s.material = "synthetic (independent forms)";
  s.note = "independent blind check";
  Physics ph = c.make();
  std::vector<double> E;
  for (int i = 0; i < c.specimens; ++i) {
    SpecimenInfo sp;
    sp.id = "S" + std::to_string(i + 1);
    sp.section = Section{4.34e-3 * (1 + 0.08 * rng.n(1)), 0, 0.42e-3 * (1 + 0.1 * rng.n(1))};
    sp.section.width_m = sp.section.depth_m;
    sp.length_m = 90e-3;
    s.specimens.push_back(sp);
    E.push_back(2e9 * std::exp(0.3 * rng.n(1)));
  }
  s.tests_of_specimen.resize(c.specimens);
  for (int i = 0; i < c.specimens; ++i) {
    ph.reset_specimen();
    const Section& sec = s.specimens[i].section;
    for (const auto& pl : c.plan) {
      ph.reset_test();
      TestInfo t;
      t.specimen = static_cast<std::size_t>(i);
      t.span_m = pl.span;
      t.indenter_diameter_m = 8e-3;
      t.support_diameter_m = 10e-3;
      t.speed_m_per_s = pl.speed_mm_min * 1e-3 / 60;
      t.protocol = "independent";
      t.id = s.specimens[i].id + "_L" + std::to_string(std::lround(pl.span * 1e3)) + "_" +
             std::to_string(s.tests.size());
      t.file = t.id + ".csv";
      const double peak = pl.strain * 0.015 * pl.span * pl.span / (6 * sec.depth_m);
      // Crosshead path at 20 Hz.
      std::vector<double> tk{0}, uk{0};
      for (const auto& [f, hold] : pl.path) {
        const double du = hold > 0 ? 0 : f * peak - uk.back();
        tk.push_back(tk.back() + (hold > 0 ? hold : std::abs(du) / t.speed_m_per_s));
        uk.push_back(uk.back() + du);
      }
      std::size_t k = 0;
      for (double tt = 0; tt <= tk.back() + 1e-12; tt += 0.05) {
        while (k + 2 < tk.size() && tt > tk[k + 1]) ++k;
        const double a = std::clamp((tt - tk[k]) / std::max(1e-12, tk[k + 1] - tk[k]), 0.0, 1.0);
        t.recording.time_s.push_back(tt);
        t.recording.displacement_m.push_back(std::round((uk[k] + a * (uk[k + 1] - uk[k])) / 1e-7) * 1e-7);
      }
      const double kb = beam_k(E[i], ph.shear_one_G ? ph.G : 0, pl.span, sec.depth_m, sec.wall_m);
      const double travel = *std::max_element(t.recording.displacement_m.begin(), t.recording.displacement_m.end());
      // Force for crosshead history u with zero offset u0: x = delta + series(F(delta)).
      auto simulate = [&](double u0, std::size_t n) {
        std::vector<double> F(n);
        double prev = 0;
        for (std::size_t q = 0; q < n; ++q) {
          const double x = ph.contact(t.recording.displacement_m[q] - u0);
          const double dt = q ? t.recording.time_s[q] - t.recording.time_s[q - 1] : 0.0;
          // Bisection on delta in [0, x]: the series part is monotone in the force.
          double lo = 0, hi = x;
          for (int it = 0; it < 60 && hi > 0; ++it) {
            const double mid = 0.5 * (lo + hi);
            const double f = kb * mid;  // series parts depend on the force, ~k delta
            (mid + ph.series(f) < x ? lo : hi) = mid;
          }
          const double delta = 0.5 * (lo + hi);
          F[q] = std::max(0.0, ph.force(delta, q ? delta - prev : 0.0, dt, kb, sec.depth_m, pl.span, travel));
          prev = delta;
        }
        return F;
      };
      // Zero offset from a preload of 0.05-0.15 N at zero crosshead travel.
      const double pre = rng.u(0.05, 0.15);
      double lo = -2e-3, hi = 0;
      for (int it = 0; it < 50; ++it) {
        const double mid = 0.5 * (lo + hi);
        ph.reset_test();
        (simulate(mid, 1)[0] > pre ? lo : hi) = mid;
      }
      ph.reset_test();
      t.recording.force_N = simulate(0.5 * (lo + hi), t.recording.size());
      const double rho = rng.u(0.5, 0.9), marg = rng.u(0.004, 0.010), innov = marg * std::sqrt(1 - rho * rho);
      double a = rng.n(marg);
      for (auto& f : t.recording.force_N) {
        a = rho * a + rng.n(innov);
        f = std::round((f + a + rng.n(0.002)) / 0.005) * 0.005;
      }
      t.analysed = t.recording.size();
      s.tests_of_specimen[i].push_back(s.tests.size());
      s.tests.push_back(std::move(t));
    }
  }
  for (auto& sp : s.specimens) {  // measured with 1 % error
    sp.section.depth_m *= 1 + 0.01 * rng.n(1);
    sp.section.width_m = sp.section.depth_m;
    sp.section.wall_m *= 1 + 0.01 * rng.n(1);
  }
  out.truth = {{"case", c.name}, {"expected", c.expected}};
  return out;
}

// Elastic force with no extra physics.
Physics elastic() {
  Physics p;
  p.force = [](double d, double, double, double k, double, double, double) { return k * d; };
  return p;
}

std::vector<PlanTest> three_spans() {
  return {{30e-3, 2, 0.5, {{1, 0}, {0.05, 0}}},
          {50e-3, 2, 0.75, {{1, 0}, {0.05, 0}}},
          {70e-3, 2, 1.0, {{1, 0}, {0.05, 0}}}};
}

std::vector<Case> cases() {
  std::vector<Case> c;
  c.push_back({"null_a", "none", three_spans(), 4, elastic});
  c.push_back({"null_b", "none", {{40e-3, 5, 0.8, {{1, 0}, {0.05, 0}}}}, 6, elastic});
  c.push_back({"shear_one_G", "shear_deformation", three_spans(), 4, [] {
                 Physics p = elastic();
                 p.shear_one_G = true;
                 p.G = 0.15e9;
                 return p;
               }});
  auto hertz = [](double C) {
    return [C] {
      Physics p = elastic();
      p.series = [C](double F) { return C * std::cbrt(F * F); };
      return p;
    };
  };
  // C: ~8 % of the 30 mm compliance at 8 N.
  const double C30 = 0.03 * 0.03 * 0.03 / (48 * 2e9 * 10.05e-12);
  const double Ch = 0.08 * C30 * 8.0 / std::cbrt(64.0);
  c.push_back({"indentation_one_span", "none", {{30e-3, 2, 0.6, {{1, 0}, {0.05, 0}}}}, 5, hertz(Ch)});
  c.push_back({"indentation_two_spans", "local_indentation",
               {{30e-3, 2, 0.6, {{1, 0}, {0.05, 0}}}, {60e-3, 2, 0.9, {{1, 0}, {0.05, 0}}}}, 4, hertz(Ch)});
  c.push_back({"friction_two_spans", "support_friction",
               {{40e-3, 5, 0.7, {{1, 0}, {0.05, 0}}}, {60e-3, 5, 0.9, {{1, 0}, {0.05, 0}}}}, 4, [] {
                 Physics p;
                 auto s = std::make_shared<double>(1.0);
                 p.reset_test = [s] { *s = 1.0; };
                 p.force = [s](double d, double dd, double, double k, double D, double L, double travel) {
                   if (dd != 0) *s = std::clamp(*s + (dd > 0 ? 1 : -1) * 2 * std::abs(dd) / (0.01 * travel), -1.0, 1.0);
                   return k * d / (1 - 1.5 * 0.2 * D / L * *s);
                 };
                 return p;
               }});
  c.push_back({"damage_cycles", "damage",
               {{50e-3, 5, 1.0, {{0.3, 0}, {0.02, 0}, {0.55, 0}, {0.02, 0}, {0.8, 0}, {0.02, 0}, {1.0, 0}, {0.02, 0}}}},
               5, [] {
                 Physics p;
                 auto emax = std::make_shared<double>(0.0);
                 p.reset_specimen = [emax] { *emax = 0; };
                 p.force = [emax](double d, double, double, double k, double D, double L, double) {
                   *emax = std::max(*emax, 6 * D * d / (L * L));
                   const double e0 = 0.006, dmg = std::min(0.5, 0.08 * std::max(0.0, *emax / e0 - 1));
                   return k * (1 - dmg) * d;
                 };
                 return p;
               }});
  c.push_back({"prony_two_branches", "viscoelasticity",
               {{40e-3, 2, 0.8, {{1, 0}, {1, 30}, {0.05, 0}}}, {60e-3, 20, 0.8, {{1, 0}, {0.05, 0}}}}, 4, [] {
                 Physics p;
                 auto f = std::make_shared<std::array<double, 2>>();
                 p.reset_test = [f] { *f = {0, 0}; };
                 p.force = [f](double d, double dd, double dt, double k, double, double, double) {
                   const double beta[2] = {0.04, 0.05}, tau[2] = {2.0, 40.0};
                   double extra = 0;
                   for (int m = 0; m < 2; ++m) {
                     (*f)[m] = ((*f)[m] + beta[m] * k * dd) / (1 + dt / tau[m]);
                     extra += (*f)[m];
                   }
                   return k * d + extra;
                 };
                 return p;
               }});
  // Two Prony branches again, but one speed, load-unload, no hold: the design cannot show rate
  // dependence, so nothing may be named for it.
  c.push_back({"prony_one_speed_no_hold", "none",
               {{40e-3, 5, 0.8, {{1, 0}, {0.05, 0}}}, {60e-3, 5, 0.8, {{1, 0}, {0.05, 0}}}}, 4, [] {
                 Physics p;
                 auto f = std::make_shared<std::array<double, 2>>();
                 p.reset_test = [f] { *f = {0, 0}; };
                 p.force = [f](double d, double dd, double dt, double k, double, double, double) {
                   const double beta[2] = {0.04, 0.05}, tau[2] = {2.0, 40.0};
                   double extra = 0;
                   for (int m = 0; m < 2; ++m) {
                     (*f)[m] = ((*f)[m] + beta[m] * k * dd) / (1 + dt / tau[m]);
                     extra += (*f)[m];
                   }
                   return k * d + extra;
                 };
                 return p;
               }});
  c.push_back({"stiffening_load_train", "load_train_compliance", three_spans(), 4, [C30] {
                 Physics p = elastic();
                 p.series = [C30](double F) { return 0.08 * C30 * F / (1 + F / 20.0); };
                 return p;
               }});
  c.push_back({"quadratic_toe", "seating_toe", three_spans(), 4, [] {
                 Physics p = elastic();
                 p.contact = [](double x) {
                   const double w = 0.02e-3;
                   if (x <= 0) return 0.0;
                   return x < w ? x * x / (2 * w) : x - w / 2;
                 };
                 return p;
               }});
  return c;
}

}  // namespace

TEST(BlindForms, IndependentFormsAreNamedOrRefused) {
  const char* keep = std::getenv("STRAW_BLIND_FORMS_OUT");
  const fs::path root =
      keep ? fs::path(keep) : fs::temp_directory_path() / ("straw_blind_forms_" + std::to_string(::getpid()));
  int right = 0, n = 0, null_alarms = 0;
  unsigned long seed = 7100;
  for (const auto& c : cases()) {
    const fs::path dir = root / c.name;
    write_series(make_case(c, seed++), dir.string(), "plain");
    const Diagnosis d = diagnose(read_series(dir.string()));
    std::vector<std::string> named;
    for (const auto& m : d.missing_physics)
      if (m != "unexplained") named.push_back(m);
    const std::string got = named.empty() ? "none" : named.size() == 1 ? named[0] : "several";
    std::string all;
    for (const auto& m : d.missing_physics) all += " " + m;
    std::cout << c.name << ": expected " << c.expected << ", named [" << all << " ]\n";
    ++n;
    if (got == c.expected) ++right;
    if (c.expected == "none" && got != "none") ++null_alarms;
    // Where the design cannot show the physics the report says which test would.
    if (c.name == "indentation_one_span")
      for (const auto& [id, st] : d.identifiability)
        if (id == "local_indentation") EXPECT_NE(st.find("second span"), std::string::npos) << st;
  }
  std::cout << "independent forms: " << right << "/" << n << " right\n";
  if (!keep) fs::remove_all(root);
  EXPECT_EQ(null_alarms, 0);
  EXPECT_GE(right, n - 2);
}
