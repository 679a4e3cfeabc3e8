// Closed-form beam theory of the three-point bending test: Euler-Bernoulli (Eq. 6-7 of the paper)
// and Timoshenko with Cowper's shear coefficient of a hollow circular section.  No deal.II here,
// so that every layer (DEM checks, comparison, diagnosis) can use it cheaply.  SI units.
#pragma once

namespace straw::beam {

/// Hollow circular cross-section (outer diameter D, wall t); t = D/2 is a solid rod.
struct TubeSection {
  double outer_diameter_m;
  double wall_thickness_m;
  double inner_diameter() const { return outer_diameter_m - 2.0 * wall_thickness_m; }
  double area() const;
  double second_moment() const;  // Eq. 7
  double polar_moment() const;   // J = 2 I
};

/// Cowper (1966): k = 6(1+nu)(1+m^2)^2 / ((7+6nu)(1+m^2)^2 + (20+12nu) m^2), m = r_in/r_out.
double cowper_shear_coefficient(const TubeSection& section, double poisson_ratio);

/// Material of a beam: axial modulus and transverse shear modulus (isotropic: G = E/(2(1+nu))).
struct BeamMaterial {
  double axial_modulus_Pa;
  double shear_modulus_Pa;
  double poisson_ratio;  // enters Cowper's coefficient only
  static BeamMaterial isotropic(double E, double nu);
  /// Transversely isotropic about the beam axis: Cowper's coefficient with the Poisson ratio nu*
  /// that couples bending and shear in Saint-Venant flexure, nu* / (1 + nu*) = 2 nu_LT G_LT / E_L
  /// (= nu for an isotropic solid).  Checked against the 3D FE tube in tests/fem.
  static BeamMaterial transversely_isotropic(double E_L, double G_LT, double nu_LT);
};

/// Midspan deflection per unit central load (m/N) of a simply supported beam of span L.
/// Bending part: L^3 / (48 E I).  Shear part: L / (4 k G A).  Overhangs beyond the supports
/// carry no load and do not change either part (they matter only under self-weight).
double bending_compliance(double span_m, double E, double I);
double shear_compliance(double span_m, double shear_coefficient, double G, double area);
double euler_bernoulli_compliance(double span_m, const TubeSection& s, const BeamMaterial& m);
double timoshenko_compliance(double span_m, const TubeSection& s, const BeamMaterial& m);

/// Midspan deflection (m, relative to the supports) under a uniform line load q (N/m, self-weight
/// q = m g) on a beam of span L with overhangs a beyond each support.  The overhangs hog the span:
/// bending part q (5 L^4 / 384 - a^2 L^2 / 16) / (E I); the shear force in the span does not depend
/// on a, so the shear part is q L^2 / (8 k G A).
double euler_bernoulli_uniform_load_deflection(double span_m, double overhang_m, double q_N_per_m,
                                               const TubeSection& s, const BeamMaterial& m);
double timoshenko_uniform_load_deflection(double span_m, double overhang_m, double q_N_per_m,
                                          const TubeSection& s, const BeamMaterial& m);

}  // namespace straw::beam
