// Viscoelasticity of the tissue: one Maxwell branch beside the elastic beam (standard linear solid).
#include "compare/diagnosis/mechanisms/common.h"

#include <algorithm>
#include <cmath>

namespace straw::diagnosis::mechanisms {

namespace {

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

}  // namespace

std::unique_ptr<Mechanism> make_viscoelasticity() { return std::make_unique<Viscoelasticity>(); }

}  // namespace straw::diagnosis::mechanisms
