// The equilibrium LP: contact forces inside friction pyramids balancing every solved object's
// weight, with slacks that measure how far each object is from rest. Solved with COIN-OR CLP.
#include "pileplan/grounding/static_equilibrium.h"

#include <coin/ClpSimplex.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pileplan/error.h"

namespace pileplan::grounding {

void EquilibriumParams::validate() const {
  auto bad = [](const char* field, const std::string& why) {
    throw Error(SourceLocation{"", 0, 0, field}, why);
  };
  if (!std::isfinite(friction) || friction < 0 || friction > 10)
    bad("friction", "must be between 0 and 10");
  if (friction_sides < 3 || friction_sides > 64) bad("friction_sides", "must be between 3 and 64");
  if (!std::isfinite(default_density) || default_density <= 0)
    bad("density", "must be positive (kg/m³)");
  if (!std::isfinite(tolerance) || tolerance <= 0 || tolerance >= 1)
    bad("tolerance", "must be between 0 and 1");
}

namespace {

// Half the largest size: the lever arm that scales an object's torque balance.
double lever(const Object& o) {
  switch (o.shape) {
    case ShapeType::kBox:
      return 0.5 * o.extents.maxCoeff();
    case ShapeType::kCylinder:
      return std::max(o.radius, 0.5 * o.height);
    case ShapeType::kSphere:
      return o.radius;
  }
  return 1;
}

}  // namespace

struct EquilibriumLp::Impl {
  const Scene& scene;
  double tolerance;
  ClpSimplex lp;
  std::vector<int> row_of;  // first of the object's six rows, -1 for static objects
  // Per patch: its first column and its number of columns.
  std::vector<std::pair<int, int>> patch_columns;
  std::vector<std::pair<int, int>> patch_objects;
  int forces = 0;  // columns before the slacks
  std::vector<double> rhs;

  Impl(const Scene& s, const std::vector<ContactPatch>& patches, const std::vector<double>& masses,
       const EquilibriumParams& params)
      : scene(s), tolerance(params.tolerance) {
    const std::size_t n = s.objects.size();
    // Rows: six per movable object (force x y z, torque x y z), scaled to its weight.
    row_of.assign(n, -1);
    std::vector<double> weight(n, 0), arm(n, 1);
    int rows = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (s.objects[i].is_static) continue;
      row_of[i] = rows;
      rows += 6;
      weight[i] = std::max(masses[i], 1e-9) * 9.81;
      arm[i] = std::max(lever(s.objects[i]), 1e-4);
    }
    // Columns: one per friction-pyramid edge per patch vertex (force on b = λ (n + μ t)), then a
    // positive and a negative slack per row.
    std::vector<int> starts{0};
    std::vector<int> index;
    std::vector<double> value;
    const int sides = params.friction_sides;
    for (const ContactPatch& patch : patches) {
      const int first = static_cast<int>(starts.size()) - 1;
      const Eigen::Vector3d nrm = patch.normal;
      const Eigen::Vector3d u = nrm.unitOrthogonal(), w = nrm.cross(u);
      for (const Eigen::Vector3d& p : patch.points) {
        for (int e = 0; e < sides; ++e) {
          const double t = 2 * std::numbers::pi * e / sides;
          const Eigen::Vector3d g = nrm + params.friction * (std::cos(t) * u + std::sin(t) * w);
          auto put = [&](int obj, double sign) {
            const auto k = static_cast<std::size_t>(obj);
            if (row_of[k] < 0) return;
            const Eigen::Vector3d f = sign * g / weight[k];
            const Eigen::Vector3d tau =
                sign * (p - s.objects[k].position).cross(g) / (weight[k] * arm[k]);
            for (int r = 0; r < 3; ++r) {
              index.push_back(row_of[k] + r);
              value.push_back(f[r]);
            }
            for (int r = 0; r < 3; ++r) {
              index.push_back(row_of[k] + 3 + r);
              value.push_back(tau[r]);
            }
          };
          put(patch.b, 1);
          put(patch.a, -1);
          starts.push_back(static_cast<int>(index.size()));
        }
      }
      patch_columns.emplace_back(first, static_cast<int>(starts.size()) - 1 - first);
      patch_objects.emplace_back(patch.a, patch.b);
    }
    forces = static_cast<int>(starts.size()) - 1;
    for (int r = 0; r < rows; ++r)
      for (double sign : {1.0, -1.0}) {
        index.push_back(r);
        value.push_back(sign);
        starts.push_back(static_cast<int>(index.size()));
      }
    const int cols = static_cast<int>(starts.size()) - 1;
    std::vector<double> col_lo(static_cast<std::size_t>(cols), 0.0);
    std::vector<double> col_hi(static_cast<std::size_t>(cols), COIN_DBL_MAX);
    std::vector<double> cost(static_cast<std::size_t>(cols), 0.0);
    std::fill(cost.begin() + forces, cost.end(), 1.0);
    // Contact forces hold each object's weight: force z = 1 in weight units, the rest 0.
    rhs.assign(static_cast<std::size_t>(rows), 0.0);
    for (std::size_t i = 0; i < n; ++i)
      if (row_of[i] >= 0) rhs[static_cast<std::size_t>(row_of[i] + 2)] = 1;
    lp.setLogLevel(0);
    lp.loadProblem(cols, rows, starts.data(), index.data(), value.data(), col_lo.data(),
                   col_hi.data(), cost.data(), rhs.data(), rhs.data());
    // The rows are scaled to each object's weight already; CLP's own scaling made it report
    // optimal solutions of the scaled problem that are not optimal for ours.
    lp.scaling(0);
  }

  EquilibriumResult solve(const std::vector<EquilibriumProblem::Role>& roles) {
    using Role = EquilibriumProblem::Role;
    const std::size_t n = scene.objects.size();
    auto role = [&](int i) {
      const auto k = static_cast<std::size_t>(i);
      return scene.objects[k].is_static && roles[k] != Role::kGone ? Role::kFixed : roles[k];
    };
    for (std::size_t i = 0; i < n; ++i) {
      if (row_of[i] < 0) continue;
      const bool solved = role(static_cast<int>(i)) == Role::kSolved;
      for (int r = 0; r < 6; ++r) {
        const int row = row_of[i] + r;
        lp.setRowLower(row, solved ? rhs[static_cast<std::size_t>(row)] : -COIN_DBL_MAX);
        lp.setRowUpper(row, solved ? rhs[static_cast<std::size_t>(row)] : COIN_DBL_MAX);
        for (int c : {forces + 2 * row, forces + 2 * row + 1})
          lp.setColumnUpper(c, solved ? COIN_DBL_MAX : 0);
      }
    }
    for (std::size_t k = 0; k < patch_columns.size(); ++k) {
      const auto [a, b] = patch_objects[k];
      const bool gone = role(a) == Role::kGone || role(b) == Role::kGone;
      const auto [first, count] = patch_columns[k];
      for (int c = first; c < first + count; ++c) lp.setColumnUpper(c, gone ? 0 : COIN_DBL_MAX);
    }
    lp.dual();
    if (lp.status() != 0 || lp.secondaryStatus() != 0) lp.primal();
    const double* x = lp.primalColumnSolution();
    EquilibriumResult result;
    result.residual.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      if (row_of[i] < 0 || role(static_cast<int>(i)) != Role::kSolved) continue;
      double miss = 0;
      for (int r = 0; r < 6; ++r) {
        const int c = forces + 2 * (row_of[i] + r);
        miss += std::abs(x[c] - x[c + 1]);
      }
      result.residual[i] = miss;
      if (miss > tolerance) result.cannot_rest.push_back(static_cast<int>(i));
    }
    return result;
  }
};

EquilibriumLp::EquilibriumLp(const Scene& scene, const std::vector<ContactPatch>& patches,
                             const std::vector<double>& masses, const EquilibriumParams& params)
    : impl_(std::make_unique<Impl>(scene, patches, masses, params)) {}
EquilibriumLp::~EquilibriumLp() = default;

EquilibriumResult EquilibriumLp::solve(const std::vector<EquilibriumProblem::Role>& roles) {
  return impl_->solve(roles);
}

EquilibriumResult solve_equilibrium(const EquilibriumProblem& problem,
                                    const EquilibriumParams& params) {
  EquilibriumLp lp(*problem.scene, *problem.patches, problem.masses, params);
  return lp.solve(problem.roles);
}

}  // namespace pileplan::grounding
