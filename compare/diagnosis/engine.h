// The suite's own DEM straw as the simulation of a series (`[analysis] simulation = "dem"`): the
// quasi-static route of dem/ run per test, through its public contract (dem/bending_run.h)
// only, with the named physics switched on inside the engine:
//   shear deformation   the bonds' shear stiffness set for G = E / (E/G) (bond_parameters_for_beam),
//   local indentation   the straw's contact shear modulus of the Hertz straw-steel contacts, their
//                       curvature the specimen's outer surface (Hertz radius D/2, not the 1 mm
//                       sphere's: the sphere size is the discretisation, the tube is the straw),
//   support friction    the straw-steel static friction of the Hertz-Mindlin contacts.
// The straw is the case's (units, spheres, contacts) in the axis topology, one bond per unit pair,
// so that bending and shear rigidity map independently: the contact topology's inclined bonds tie
// GA to EI (its bond network reaches E/G of 1.05 (its own) to about 2.6 (k_tb -> 0) only, below every
// straw's E/G; measured with bond_parameters_for_beam), and its short spans carry a span-dependent
// extra compliance (secant at 30 mm 0.88 of Euler-Bernoulli, 1.005 at 60 mm).  The baseline: shear
// compliance 1 % of the bending compliance at each span (absorbed by E), stiff contacts (10 GPa), no
// friction.  Used by the DEM route
// of `straw diagnose` and by the engine-truth generator (engine_synth.h).
#pragma once

#include <atomic>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "compare/diagnosis/fit.h"
#include "compare/diagnosis/series.h"

namespace straw::dem {
struct DemBendingCase;
}

namespace straw::diagnosis {

struct Diagnosis;

/// Physics switched on inside the DEM straw; the defaults are the baseline.
struct DemPhysics {
  double E_over_G = 0;       // 0: shear compliance 1 % of bending at the run's span
  double contact_G_Pa = 0;   // 0: stiff contacts (kStiffContact_Pa)
  double friction = 0;       // straw-steel static friction (rolling friction 0 throughout)
};
constexpr double kStiffContact_Pa = 10e9;

/// A load-unload curve of the engine: force against indenter travel (the crosshead's reading).
struct EngineCurve {
  std::vector<double> travel_m, force_N;
  std::size_t unloading_from = 0;  // first unloading point (= size: none)
};

/// Force at each sample of a crosshead travel history x (>= 0) from an engine curve that was run to
/// at least max(x) and back.  Loading beyond the previous peak follows the loading branch; an
/// unloading from a peak x_p follows the engine's unloading branch scaled to that peak,
/// F = L(x_p)/L(X) U(x X/x_p) (exact for the run's own peak X); reloading runs linearly from the
/// reversal point back to the loading branch at x_p.
std::vector<double> force_history(const EngineCurve& c, const std::vector<double>& travel_m);

class DemStraw {
 public:
  /// The DEM case file whose straw (units, bonds, contacts) is used; its rig is replaced per test.
  explicit DemStraw(const std::string& case_path);
  ~DemStraw();
  /// One quasi-static load-unload run of the straw at test j's span and indenter, bonds mapped to
  /// the bending rigidity E I of the test's specimen, loaded to an indenter travel of travel_m.
  EngineCurve run(const Series& s, std::size_t test, double E_Pa, const DemPhysics& p, double travel_m) const;
  /// The same for a span, an indenter diameter and a section (the generator's own geometry).
  EngineCurve run(double span_m, double indenter_diameter_m, const Section& section, double E_Pa,
                  const DemPhysics& p, double travel_m) const;
  /// Diameter of the rig's support contacts (twice the rounding of the supports' inner edges),
  /// written as the series' support_diameter_mm by the engine-truth generator.
  double support_contact_diameter_m() const;
  long runs() const { return runs_; }
  double seconds() const { return micros_ * 1e-6; }
  const std::string& case_path() const { return path_; }

 private:
  std::string path_;
  std::shared_ptr<const dem::DemBendingCase> base_;
  mutable std::atomic<long> runs_{0}, micros_{0};
};

/// The DEM route's fits: the baseline and the final model are the engine re-run.
struct EngineFit {
  std::string engine, case_path;
  std::vector<std::string> modelled;      // physics named and switched on inside the engine
  std::vector<std::string> not_modelled;  // physics named that the engine does not have
  FitResult before, after;                // statistics as fit_model's (AR(1), BIC)
  std::vector<double> E_before_Pa, E_after_Pa;  // per specimen
  DemPhysics physics;
  nlohmann::json parameters;  // the fitted engine parameters, with their ranges and objective calls
  long runs = 0;
  double seconds = 0;
  nlohmann::json to_json() const;
};

/// Re-run the series with the DEM: zero offsets from the closed-form fits, the moduli refitted (a
/// linear least-squares scale per specimen, then a re-run), each named physics the engine models
/// fitted by a bracketing search (grid, then Brent in its transform) over engine re-runs.
EngineFit fit_with_dem(const Series& s, const Diagnosis& d, const std::string& case_path, unsigned threads = 2);

}  // namespace straw::diagnosis
