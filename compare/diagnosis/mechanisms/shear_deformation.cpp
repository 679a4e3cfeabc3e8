// Shear deformation of the beam (Timoshenko, Cowper's k): one E/G for the series, or one G.
#include "compare/diagnosis/mechanisms/common.h"

#include <algorithm>
#include <cstdio>

namespace straw::diagnosis::mechanisms {

namespace {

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

}  // namespace

std::unique_ptr<Mechanism> make_shear_deformation() { return std::make_unique<ShearDeformation>(); }
std::unique_ptr<Mechanism> make_shear_deformation_one_G() { return std::make_unique<ShearDeformationOneG>(); }

}  // namespace straw::diagnosis::mechanisms
