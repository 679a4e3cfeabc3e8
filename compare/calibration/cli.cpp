// `straw anova`, `straw sensitivity`, `straw bbd`, `straw calibrate`, `straw bench calibrate`.
#include "cli.h"

#include <iostream>
#include <stdexcept>

#include "case_file.h"
#include "design_table.h"
#include "response_surface.h"

namespace straw::calibration {

namespace {

struct AnovaOptions {
  std::string table;
  std::string transform = "none";
  double shift = 0;
  std::string response;
  bool json = false;
  bool box_cox = false;
};

void run_anova(const AnovaOptions& o) {
  const DesignTable t = read_design_table(o.table, o.response);
  Transform tr;
  try {
    tr = Transform::parse(o.transform, o.shift);
  } catch (const std::invalid_argument& e) {
    throw straw::InputError("command line", 0, "--transform", e.what());
  }
  const ResponseSurfaceFit fit = fit_quadratic(t, tr);
  // Box-Cox on the raw response (with the same shift), as Design-Expert's diagnostic.
  std::optional<BoxCoxResult> bc;
  std::string bc_error;
  try {
    bc = box_cox(t, o.shift);
  } catch (const std::exception& e) {
    bc_error = e.what();
  }
  if (o.json) {
    nlohmann::json j = fit.to_json();
    j["source"] = o.table;
    if (bc) j["box_cox"] = bc->to_json();
    else j["box_cox"] = {{"why_not", bc_error}};
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << o.table << "\n" << fit.report();
  if (bc) {
    std::cout << "\nBox-Cox (response + " << o.shift << "): best lambda " << bc->lambda_best << ", 95% CI ["
              << bc->lambda_ci_low << ", " << bc->lambda_ci_high << "], recommended: " << bc->recommended
              << (bc->transform_advised ? "" : " (max/min <= 10: a transform is rarely needed)") << "\n";
  } else {
    std::cout << "\nBox-Cox: " << bc_error << "\n";
  }
}

}  // namespace

void register_commands(CLI::App& app, CLI::App& /*bench*/) {
  auto o = std::make_shared<AnovaOptions>();
  CLI::App* a = app.add_subcommand("anova", "Quadratic response surface (Eq. 9) and ANOVA (Table 5) of a design table");
  a->add_option("table", o->table, "CSV: run, factor columns (actual units), response column")->required();
  a->add_option("--transform", o->transform, "none | sqrt | log | log10 | power:LAMBDA");
  a->add_option("--shift", o->shift, "constant added to the response before the transform");
  a->add_option("--response", o->response, "response column (default: the last)");
  a->add_flag("--json", o->json, "print everything as JSON");
  a->callback([o] { run_anova(*o); });
}

}  // namespace straw::calibration
