// Seating of the specimen at the start of each loading (toe region): a softplus contact.
#include "compare/diagnosis/mechanisms/common.h"

#include <algorithm>
#include <cmath>

namespace straw::diagnosis::mechanisms {

namespace {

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

}  // namespace

std::unique_ptr<Mechanism> make_seating_toe() { return std::make_unique<SeatingToe>(); }

}  // namespace straw::diagnosis::mechanisms
