// The DEM route of the diagnosis (engine.h) and the engine-truth generator (engine_synth.h).
//   ForceHistory.*       the mapping of an engine's load-unload curve onto a crosshead history
//   DemRoute.*           the DEM straw re-run with the named physics switched on inside it: on a
//                        series whose truth is the DEM's own force with support friction, the
//                        friction coefficient the route fits is the truth's, and the fit improves
//   EngineTruth.*        the diagnosis names the physics the engines concealed (a small sample)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "compare/diagnosis/diagnose.h"
#include "compare/diagnosis/engine.h"
#include "compare/diagnosis/engine_synth.h"
#include "compare/diagnosis/evaluate.h"

using namespace straw::diagnosis;
namespace fs = std::filesystem;

namespace {

const std::string kDemCase = std::string(STRAW_SOURCE_DIR) + "/cases/paper/bending.toml";

EngineCurve linear_curve(double k, double X, double unload_k) {
  EngineCurve c;
  for (int i = 0; i <= 10; ++i) {
    c.travel_m.push_back(X * i / 10);
    c.force_N.push_back(k * X * i / 10);
  }
  c.unloading_from = c.force_N.size();
  // Unloading with a smaller force (friction reverses): from (X, kX) down with the slope unload_k,
  // until the force vanishes.
  for (int i = 9; i >= 0; --i) {
    const double x = X * i / 10, f = k * X - unload_k * (X - x);
    c.travel_m.push_back(x);
    c.force_N.push_back(std::max(0.0, f));
  }
  return c;
}

}  // namespace

TEST(ForceHistory, ElasticCurveIsOneFunctionOfTravel) {
  const EngineCurve c = linear_curve(1000, 1e-3, 1000);
  const std::vector<double> x{0, 2e-4, 5e-4, 5e-4, 3e-4, 1e-4, 4e-4, 8e-4, 1e-3, 6e-4};
  const auto F = force_history(c, x);
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(F[i], 1000 * x[i], 1e-9) << i;
}

TEST(ForceHistory, HysteresisFollowsTheUnloadingBranchScaledToItsPeak) {
  const EngineCurve c = linear_curve(1000, 1e-3, 2000);  // unloading twice as steep
  // Full unload from the curve's own peak: the branch itself.
  auto F = force_history(c, {0, 5e-4, 1e-3, 8e-4, 6e-4});
  EXPECT_NEAR(F[3], 1.0 - 2000 * 2e-4, 1e-9);
  EXPECT_NEAR(F[4], 1.0 - 2000 * 4e-4, 1e-9);
  // From half the peak: the branch scaled by 1/2 in travel and force (same slope), continuous at the
  // reversal; reloading returns linearly to the loading branch at the old peak.
  F = force_history(c, {0, 5e-4, 4e-4, 3e-4, 4e-4, 5e-4, 6e-4});
  EXPECT_NEAR(F[1], 0.5, 1e-9);
  EXPECT_NEAR(F[2], 0.5 - 2000 * 1e-4, 1e-9);
  EXPECT_NEAR(F[3], 0.5 - 2000 * 2e-4, 1e-9);
  EXPECT_NEAR(F[4], 0.1 + (0.5 - 0.1) * 0.5, 1e-9);
  EXPECT_NEAR(F[5], 0.5, 1e-9);
  EXPECT_NEAR(F[6], 0.6, 1e-9);
}

TEST(DemRoute, RecoversTheEnginesOwnFriction) {
  // Truth: the DEM straw itself with support friction (its own force, raw_engine), noise as the
  // generators add.  The route, told that friction is the missing physics, switches it on inside the
  // engine and fits it: the coefficient must come back, and the fit must improve to the noise.
  EngineSynthOptions o;
  o.mechanism = "support_friction";
  o.seed = 12;
  o.specimens = 1;
  o.dem_case = kDemCase;
  o.raw_engine = true;
  const SynthSeries syn = synthesize_from_engines(o);
  const std::string dir = (fs::temp_directory_path() / "straw_test_dem_route").string();
  write_series(syn, dir, "plain");
  const Series s = read_series(dir);
  Diagnosis d = diagnose(s);
  d.missing_physics = {"support_friction"};
  const EngineFit e = fit_with_dem(s, d, kDemCase);
  ASSERT_EQ(e.modelled, std::vector<std::string>{"support_friction"});
  const double mu_true = syn.truth["parameters"]["straw_steel_friction"].get<double>();
  const double mu = e.parameters["support_friction"]["value"].get<double>();
  EXPECT_FALSE(e.parameters["support_friction"]["on_bound"].get<bool>());
  EXPECT_NEAR(mu, mu_true, 0.1 * mu_true) << "truth " << mu_true;
  EXPECT_LT(e.after.rmse, 0.5 * e.before.rmse);
  // Load-cell noise: 4-10 mN AR(1) + 2 mN white, 5 mN steps; the rest is the route's own roughness
  // (Mindlin stick-slip states change in steps between runs at nearby mu; measured 0.025 N).
  EXPECT_LT(e.after.rmse, 0.03);
  EXPECT_LT(e.after.bic, e.before.bic - 10);
  // The moduli: the series' diameters and walls are "measured" with 1 % error, i.e. I with up to ~6 %.
  for (std::size_t i = 0; i < s.specimens.size(); ++i)
    EXPECT_NEAR(e.E_after_Pa[i] * 1e-9, syn.truth["E_true_GPa"][i].get<double>(),
                0.08 * syn.truth["E_true_GPa"][i].get<double>());
  EXPECT_GT(e.runs, 0);
  std::error_code ec;
  fs::remove_all(dir, ec);
}

TEST(EngineTruth, NamesWhatTheEnginesConcealed) {
  EvaluationOptions o;
  o.truth = "engines";
  o.dem_case = kDemCase;
  o.per_class = 1;
  o.specimens = 3;
  o.seed0 = 7200;
  o.classes = {"null", "shear_deformation", "local_indentation", "support_friction"};
  const EvaluationResult r = evaluate(o);
  for (std::size_t c = 0; c < r.classes.size(); ++c)
    EXPECT_EQ(r.correct[c], r.total[c]) << r.classes[c] << "\n" << r.table();
}

namespace {

std::vector<std::string> physics_named(const Diagnosis& d) {
  std::vector<std::string> v;
  for (const auto& m : d.missing_physics)
    if (m != "unexplained") v.push_back(m);
  return v;
}

bool named(const Diagnosis& d, const std::string& physics) {
  const auto v = physics_named(d);
  return std::find(v.begin(), v.end(), physics) != v.end();
}

Diagnosis diagnose_synth(const SynthSeries& syn, const std::string& name) {
  const std::string dir = (fs::temp_directory_path() / ("straw_test_nose_" + name)).string();
  write_series(syn, dir, "plain");
  const Diagnosis d = diagnose(read_series(dir));
  std::error_code ec;
  fs::remove_all(dir, ec);
  return d;
}

// The series without its tests at the given nose diameter (one nose left).
SynthSeries without_nose(SynthSeries syn, double nose_m) {
  Series& s = syn.series;
  std::vector<TestInfo> kept;
  for (auto& t : s.tests)
    if (std::abs(t.indenter_diameter_m - nose_m) > 1e-6) kept.push_back(t);
  s.tests = kept;
  for (auto& v : s.tests_of_specimen) v.clear();
  for (std::size_t j = 0; j < s.tests.size(); ++j) s.tests_of_specimen[s.tests[j].specimen].push_back(j);
  return syn;
}

}  // namespace

// A spring stiffening with force in the load train and a contact compliance are, on one nose, the
// same function of force; the contact's depends on the nose radius (Hertz), the load train's does
// not.  With the engine-truth design (the 30 mm test repeated with a 4 mm nose) each is named for
// what it is and not for the other; with the 4 mm tests removed the one named is not named
// silently: the other is reported competing, or the report says the second nose would tell.
TEST(EngineTruth, TwoNosesTellIndentationFromLoadTrain) {
  EngineSynthOptions o;
  o.dem_case = kDemCase;
  o.specimens = 4;
  o.mechanism = "load_train_compliance";
  o.seed = 814000;  // the first series of the class in `diagnose-evaluate --truth engines --seed 810000`
  const SynthSeries lt = synthesize_from_engines(o);
  const Diagnosis d_lt = diagnose_synth(lt, "load_train");
  EXPECT_TRUE(named(d_lt, "load_train_compliance"));
  EXPECT_FALSE(named(d_lt, "local_indentation"));

  o.mechanism = "local_indentation";
  o.seed = 812000;
  const SynthSeries in = synthesize_from_engines(o);
  const Diagnosis d_in = diagnose_synth(in, "indentation");
  EXPECT_TRUE(named(d_in, "local_indentation"));
  EXPECT_FALSE(named(d_in, "load_train_compliance"));

  const Diagnosis d_one = diagnose_synth(without_nose(lt, 4e-3), "load_train_one_nose");
  bool says_second_nose = false;
  for (const auto& [id, st] : d_one.identifiability)
    if (id == "local_indentation" && st.find("second nose diameter") != std::string::npos) says_second_nose = true;
  EXPECT_TRUE(says_second_nose);
  if (named(d_one, "local_indentation")) {
    bool load_train_competes = false;
    for (const auto& c : d_one.competing)
      if (c.alternative.rfind("load_train_compliance", 0) == 0) load_train_competes = true;
    EXPECT_TRUE(load_train_competes);
  }
}
