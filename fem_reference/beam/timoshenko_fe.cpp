// 1D Timoshenko beam element (deal.II, one translation unit).  Energy:
//   Pi = 1/2 int EI theta'^2 + 1/2 int kGA (w' - theta)^2 - int q w - F w(0)
// (Timoshenko 1921; the shear strain gamma = w' - theta).
#include "fem_reference/beam/timoshenko_fe.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <cmath>
#include <stdexcept>

namespace straw::beam {

using namespace dealii;

namespace {

/// Segments free end, support, midspan, support, free end, `cells_per_segment` cells each, so that
/// there are vertices at the supports and under the load.
void make_beam_mesh(const TimoshenkoBeam& b, unsigned cells_per_segment, Triangulation<1>& tria) {
  const double half = b.span_m / 2.0;
  std::vector<double> ends;
  if (b.overhang_m > 0) ends.push_back(-half - b.overhang_m);
  ends.insert(ends.end(), {-half, 0.0, half});
  if (b.overhang_m > 0) ends.push_back(half + b.overhang_m);
  std::vector<std::vector<double>> steps(1);
  for (std::size_t s = 0; s + 1 < ends.size(); ++s)
    for (unsigned i = 0; i < cells_per_segment; ++i) steps[0].push_back((ends[s + 1] - ends[s]) / cells_per_segment);
  GridGenerator::subdivided_hyper_rectangle(tria, steps, Point<1>(ends.front()), Point<1>(ends.back()));
}

/// The stiffness of the energy above and the load vector of the line load q.
void assemble_beam(const DoFHandler<1>& dofs, const FESystem<1>& fe, unsigned degree,
                   const AffineConstraints<double>& constraints, const TimoshenkoBeam& b, double q,
                   SparseMatrix<double>& K, Vector<double>& rhs) {
  const QGauss<1> quad(degree + 1);  // exact for the polynomial integrands
  FEValues<1> fv(fe, quad, update_values | update_gradients | update_JxW_values);
  const FEValuesExtractors::Scalar w(0), theta(1);
  const unsigned n = fe.n_dofs_per_cell();
  FullMatrix<double> Ke(n, n);
  Vector<double> fe_rhs(n);
  std::vector<types::global_dof_index> idx(n);
  for (const auto& cell : dofs.active_cell_iterators()) {
    fv.reinit(cell);
    Ke = 0;
    fe_rhs = 0;
    for (unsigned qp = 0; qp < quad.size(); ++qp) {
      const double JxW = fv.JxW(qp);
      for (unsigned i = 0; i < n; ++i) {
        const double dth_i = fv[theta].gradient(i, qp)[0];
        const double gam_i = fv[w].gradient(i, qp)[0] - fv[theta].value(i, qp);
        for (unsigned j = 0; j < n; ++j) {
          const double dth_j = fv[theta].gradient(j, qp)[0];
          const double gam_j = fv[w].gradient(j, qp)[0] - fv[theta].value(j, qp);
          Ke(i, j) += (b.EI_N_m2 * dth_i * dth_j + b.kGA_N * gam_i * gam_j) * JxW;
        }
        fe_rhs(i) += q * fv[w].value(i, qp) * JxW;
      }
    }
    cell->get_dof_indices(idx);
    constraints.distribute_local_to_global(Ke, fe_rhs, idx, K, rhs);
  }
}

}  // namespace

TimoshenkoFeResult solve_timoshenko_fe(const TimoshenkoBeam& b, double F, double q, unsigned cells_per_segment,
                                       unsigned degree) {
  if (!(b.span_m > 0 && b.overhang_m >= 0 && b.EI_N_m2 > 0 && b.kGA_N > 0))
    throw std::invalid_argument("solve_timoshenko_fe: span, EI, kGA must be > 0, overhang >= 0");
  if (degree < 2 || cells_per_segment < 1)
    throw std::invalid_argument("solve_timoshenko_fe: degree >= 2 and >= 1 cell per segment");
  const double half = b.span_m / 2.0;

  Triangulation<1> tria;
  make_beam_mesh(b, cells_per_segment, tria);
  // w of degree p, theta of degree p - 1: the interpolation that does not lock.
  const FESystem<1> fe(FE_Q<1>(degree), 1, FE_Q<1>(degree - 1), 1);
  DoFHandler<1> dofs(tria);
  dofs.distribute_dofs(fe);

  const double tol = 1e-9 * b.span_m;
  auto vertex_dof = [&](double x, unsigned component) {
    for (const auto& cell : dofs.active_cell_iterators())
      for (unsigned v = 0; v < 2; ++v)
        if (std::abs(cell->vertex(v)[0] - x) < tol) return cell->vertex_dof_index(v, component);
    throw std::logic_error("solve_timoshenko_fe: no vertex at x = " + std::to_string(x));
  };

  AffineConstraints<double> constraints;
  for (double x : {-half, half}) constraints.add_line(vertex_dof(x, 0));  // w = 0: hinges
  constraints.close();

  DynamicSparsityPattern dsp(dofs.n_dofs());
  DoFTools::make_sparsity_pattern(dofs, dsp, constraints, false);
  SparsityPattern sp;
  sp.copy_from(dsp);
  SparseMatrix<double> K(sp);
  Vector<double> rhs(dofs.n_dofs()), u(dofs.n_dofs());
  assemble_beam(dofs, fe, degree, constraints, b, q, K, rhs);
  // The central point load acts on the midspan deflection dof.
  {
    Vector<double> point(1);
    point(0) = F;
    std::vector<types::global_dof_index> mid{vertex_dof(0.0, 0)};
    constraints.distribute_local_to_global(point, mid, rhs);
  }

  SparseDirectUMFPACK solver;
  solver.initialize(K);
  solver.vmult(u, rhs);
  constraints.distribute(u);

  TimoshenkoFeResult r;
  r.midspan_deflection_m = u(vertex_dof(0.0, 0)) - 0.5 * (u(vertex_dof(-half, 0)) + u(vertex_dof(half, 0)));
  r.support_rotation_rad = u(vertex_dof(half, 1));
  r.dofs = dofs.n_dofs();
  return r;
}

}  // namespace straw::beam
