// Truth that is not the fitted model: synthetic series whose forces come from the suite's own DEM
// straw (engine.h) with a physics switched on inside it, or from functional forms other than the
// catalogue's, with the shared generator's noise, preload and quantisation (synth.h).
//
// Classes (`straw diagnose-evaluate --truth engines`):
//   null                   Euler-Bernoulli (Eq. 6), nothing else
//   shear_deformation      DEM straw, bonds' shear stiffness for E/G in [4, 12]
//   local_indentation      DEM straw, straw-steel Hertz contacts with a contact shear modulus
//                          log-uniform in a range of a few per cent of the short-span compliance
//                          (curved as the tube, Hertz radius D/2: engine.h)
//   support_friction       DEM straw, straw-steel Coulomb friction mu in [0.05, 0.25] (Table 1: 0.8)
//   load_train_compliance  a stiffening spring c F / (1 + F / 20 N) in series (c: 3-10 % of the
//                          30 mm compliance)
//   viscoelasticity        two Prony branches (tau 1-4 s and 20-60 s, 2-5 % each)
//   damage                 d = a (eps_max / eps_0 - 1), capped at 0.5, secant unloading
// A DEM class's effect is the engine's own: F = F_EB + (k_EB / k_DEM) (F_DEM,on - F_DEM,off), the
// difference of two quasi-static load-unload runs of the same straw with the physics on and off,
// scaled from the DEM baseline's stiffness to Euler-Bernoulli's (the discrete chain of 1.5 mm
// rigid units differs from the continuum by a span-dependent few per cent, which is the engine's
// discretisation, not a physics left out).
// Design (every class): per specimen, in run order, 30 mm load-unload at 2 mm/min, 60 mm
// load-hold(30 s)-unload at 20 mm/min, 45 mm load-unload at 10 mm/min, to surface strains of
// 0.75, 1.1 and 1.5 % with an 8 mm nose, then 30 mm load-unload at 5 mm/min with a 4 mm nose:
// four speeds, a hold, unloading, three spans, two noses (contact compliance against a load train).
#pragma once

#include <string>
#include <vector>

#include "compare/diagnosis/synth.h"

namespace straw::diagnosis {

struct EngineSynthOptions {
  std::string mechanism = "null";
  unsigned long seed = 1;
  int specimens = 4;
  double sample_rate_hz = 10;
  std::string dem_case;  // the DEM straw (cases/paper/bending.toml)
  // DEM classes: the engine's force itself, F = F_DEM,on (its discretisation and its own geometric
  // nonlinearity included), instead of Euler-Bernoulli plus the engine's effect: the truth the DEM
  // route (engine.h) must reproduce, not one for the closed-form catalogue.
  bool raw_engine = false;
};

/// The classes of the engine-truth generator, in order (null first).
const std::vector<std::string>& engine_truth_classes();

SynthSeries synthesize_from_engines(const EngineSynthOptions& o);

}  // namespace straw::diagnosis
