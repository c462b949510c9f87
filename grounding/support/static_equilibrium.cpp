// The equilibrium LP: contact forces inside friction pyramids balancing every solved object's
// weight, with slacks that measure how far each object is from rest. Solved with COIN-OR CLP.
#include "pileplan/grounding/static_equilibrium.h"

#include <coin/ClpSimplex.hpp>

#include <algorithm>
#include <cmath>
#include <map>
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
  // One friction-pyramid edge at one patch vertex: the force on b is λ (n + μ t); its effect on
  // the six balance rows of b and (negated) of a, each scaled to that object's weight and size.
  struct Patch {
    int a = 0, b = 0;
    int edges = 0;
    std::vector<double> on_a, on_b;  // 6 per edge; empty for a static object
  };
  const Scene& scene;
  double tolerance;
  std::vector<Eigen::Vector2d> tilts;  // per case
  bool tilted = false;
  // Per case, per object: the weight to hold in units of the first case's weight.
  std::vector<std::vector<double>> load;
  std::vector<Patch> patches;
  std::vector<std::vector<int>> patches_of;  // per object, the patches it is in
  // One solver for all solves: a fresh ClpSimplex costs more than a small pile's whole solve
  // (its messages above all).
  ClpSimplex lp;
  // Residuals per (mass case, component objects, its contacts), bounded in size.
  std::map<std::vector<int>, std::vector<double>> memo;
  // The reference solution's force per pyramid edge, [case][patch][edge]; empty until solved.
  std::vector<std::vector<std::vector<double>>> reference;
  bool recording = false;
  static constexpr std::size_t kMemoLimit = 1 << 16;

  Impl(const Scene& s, const std::vector<ContactPatch>& contact,
       const std::vector<std::vector<double>>& mass_cases, const EquilibriumParams& params,
       const std::vector<Eigen::Vector2d>& case_tilts)
      : scene(s), tolerance(params.tolerance), tilts(case_tilts) {
    const std::size_t n = s.objects.size();
    if (mass_cases.empty()) throw Error(SourceLocation{"", 0, 0, "masses"}, "no mass case given");
    if (tilts.empty()) tilts.assign(mass_cases.size(), Eigen::Vector2d::Zero());
    if (tilts.size() != mass_cases.size())
      throw Error(SourceLocation{"", 0, 0, "tilts"}, "one tilt per mass case");
    for (const auto& t : tilts) {
      if (!t.allFinite() || t.norm() > 0.5)
        throw Error(SourceLocation{"", 0, 0, "tilts"},
                    "a tilt is a horizontal share of at most 0.5");
      tilted = tilted || !t.isZero();
    }
    for (const auto& m : mass_cases)
      if (m.size() != n) throw Error(SourceLocation{"", 0, 0, "masses"}, "one mass per object");
    const std::vector<double>& masses = mass_cases.front();
    for (const auto& m : mass_cases) {
      load.emplace_back(n, 1.0);
      for (std::size_t i = 0; i < n; ++i)
        load.back()[i] = std::max(m[i], 1e-9) / std::max(masses[i], 1e-9);
    }
    lp.setLogLevel(0);
    patches_of.resize(n);
    const int sides = params.friction_sides;
    for (const ContactPatch& cp : contact) {
      Patch patch;
      patch.a = cp.a;
      patch.b = cp.b;
      const Eigen::Vector3d nrm = cp.normal;
      const Eigen::Vector3d u = nrm.unitOrthogonal(), w = nrm.cross(u);
      auto put = [&](std::vector<double>& out, int obj, double sign, const Eigen::Vector3d& p,
                     const Eigen::Vector3d& g) {
        const auto k = static_cast<std::size_t>(obj);
        if (s.objects[k].is_static) return;
        const double weight = std::max(masses[k], 1e-9) * 9.81;
        const double arm = std::max(lever(s.objects[k]), 1e-4);
        const Eigen::Vector3d f = sign * g / weight;
        const Eigen::Vector3d tau = sign * (p - s.objects[k].position).cross(g) / (weight * arm);
        out.insert(out.end(), {f.x(), f.y(), f.z(), tau.x(), tau.y(), tau.z()});
      };
      for (const Eigen::Vector3d& p : cp.points)
        for (int e = 0; e < sides; ++e) {
          const double t = 2 * std::numbers::pi * e / sides;
          const Eigen::Vector3d g = nrm + params.friction * (std::cos(t) * u + std::sin(t) * w);
          put(patch.on_b, cp.b, 1, p, g);
          put(patch.on_a, cp.a, -1, p, g);
          ++patch.edges;
        }
      patches_of[static_cast<std::size_t>(cp.a)].push_back(static_cast<int>(patches.size()));
      patches_of[static_cast<std::size_t>(cp.b)].push_back(static_cast<int>(patches.size()));
      patches.push_back(std::move(patch));
    }
  }

  // The balance of the objects of one component (touching solved objects), as one small LP:
  // rows for them only, columns for the contacts they are in (a fixed or static partner just
  // takes the reaction). Fills the residual of each.
  void solve_component(const std::vector<int>& objects, const std::vector<char>& live_patch,
                       const std::vector<char>& pinned, const std::vector<int>& cases,
                       std::vector<EquilibriumResult>& results) {
    const std::size_t n = scene.objects.size();
    std::vector<int> row_of(n, -1);
    for (std::size_t k = 0; k < objects.size(); ++k)
      row_of[static_cast<std::size_t>(objects[k])] = static_cast<int>(6 * k);
    const int rows = static_cast<int>(6 * objects.size());
    std::vector<int> used;  // patches, in ascending order
    for (int o : objects)
      for (int p : patches_of[static_cast<std::size_t>(o)])
        if (live_patch[static_cast<std::size_t>(p)]) used.push_back(p);
    std::sort(used.begin(), used.end());
    used.erase(std::unique(used.begin(), used.end()), used.end());
    // A component with the same objects and contacts as one solved before (the untouched part
    // of a cascade, the same neighbourhood in another removal) has the same answer.
    std::vector<int> key{0};
    key.insert(key.end(), objects.begin(), objects.end());
    key.push_back(-1);
    // Contacts with a pinned object carry the reference's forces.
    std::vector<char> pinned_patch(used.size(), 0);
    for (std::size_t u = 0; u < used.size(); ++u) {
      const Patch& patch = patches[static_cast<std::size_t>(used[u])];
      pinned_patch[u] =
          pinned[static_cast<std::size_t>(patch.a)] || pinned[static_cast<std::size_t>(patch.b)];
      key.push_back(pinned_patch[u] ? -2 - used[u] : used[u]);
    }
    std::vector<std::size_t> todo;  // entries of `cases` still to solve
    for (std::size_t c = 0; c < cases.size(); ++c) {
      key[0] = cases[c];
      const auto hit = recording ? memo.end() : memo.find(key);
      if (hit == memo.end()) {
        todo.push_back(c);
        continue;
      }
      for (std::size_t k = 0; k < objects.size(); ++k)
        results[c].residual[static_cast<std::size_t>(objects[k])] = hit->second[k];
    }
    if (todo.empty()) return;

    std::vector<int> starts{0};
    std::vector<int> index;
    std::vector<double> value;
    auto add = [&](int obj, const std::vector<double>& coeff, int edge) {
      const int r0 = row_of[static_cast<std::size_t>(obj)];
      if (r0 < 0 || coeff.empty()) return;
      for (int r = 0; r < 6; ++r) {
        index.push_back(r0 + r);
        value.push_back(coeff[static_cast<std::size_t>(6 * edge + r)]);
      }
    };
    for (int p : used) {
      const Patch& patch = patches[static_cast<std::size_t>(p)];
      for (int e = 0; e < patch.edges; ++e) {
        // Rows in ascending order within the column (a pinned or static partner has none).
        const bool b_first =
            row_of[static_cast<std::size_t>(patch.b)] < row_of[static_cast<std::size_t>(patch.a)];
        if (b_first) {
          add(patch.b, patch.on_b, e);
          add(patch.a, patch.on_a, e);
        } else {
          add(patch.a, patch.on_a, e);
          add(patch.b, patch.on_b, e);
        }
        starts.push_back(static_cast<int>(index.size()));
      }
    }
    const int forces = static_cast<int>(starts.size()) - 1;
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
    // Contact forces hold each object's weight: force = its load in weight units along the
    // case's up (z unless tilted), torques 0.
    std::vector<double> rhs(static_cast<std::size_t>(rows), 0.0);
    auto set_loads = [&](int mass_case) {
      const Eigen::Vector2d& tilt = tilts[static_cast<std::size_t>(mass_case)];
      const double up = std::sqrt(std::max(0.0, 1 - tilt.squaredNorm()));
      for (std::size_t k = 0; k < objects.size(); ++k) {
        const double w =
            load[static_cast<std::size_t>(mass_case)][static_cast<std::size_t>(objects[k])];
        rhs[6 * k + 0] = w * tilt.x();
        rhs[6 * k + 1] = w * tilt.y();
        rhs[6 * k + 2] = w * up;
      }
    };
    set_loads(cases[todo.front()]);
    lp.loadProblem(cols, rows, starts.data(), index.data(), value.data(), col_lo.data(),
                   col_hi.data(), cost.data(), rhs.data(), rhs.data());
    // The rows are scaled to each object's weight already; CLP's own scaling made it report
    // optimal solutions of the scaled problem that are not optimal for ours.
    lp.scaling(0);
    if (memo.size() > kMemoLimit) memo.clear();
    for (std::size_t c : todo) {
      if (c != todo.front()) {
        // Only the loads change: the last basis stays dual feasible, so dual simplex resumes.
        set_loads(cases[c]);
        for (std::size_t k = 0; k < objects.size(); ++k)
          for (int r = tilted ? 0 : 2; r < 3; ++r) {
            const int row = static_cast<int>(6 * k) + r;
            lp.setRowLower(row, rhs[static_cast<std::size_t>(row)]);
            lp.setRowUpper(row, rhs[static_cast<std::size_t>(row)]);
          }
      }
      for (std::size_t u = 0, col = 0; u < used.size(); ++u) {
        const auto edges =
            static_cast<std::size_t>(patches[static_cast<std::size_t>(used[u])].edges);
        if (pinned_patch[u]) {
          const auto& ref =
              reference[static_cast<std::size_t>(cases[c])][static_cast<std::size_t>(used[u])];
          for (std::size_t e = 0; e < edges; ++e) {
            lp.setColumnLower(static_cast<int>(col + e), ref[e]);
            lp.setColumnUpper(static_cast<int>(col + e), ref[e]);
          }
        }
        col += edges;
      }
      lp.dual();
      if (lp.status() != 0 || lp.secondaryStatus() != 0) lp.primal();
      const double* x = lp.primalColumnSolution();
      if (recording) {
        auto& ref = reference[static_cast<std::size_t>(cases[c])];
        for (std::size_t u = 0, col = 0; u < used.size(); ++u) {
          const auto edges =
              static_cast<std::size_t>(patches[static_cast<std::size_t>(used[u])].edges);
          ref[static_cast<std::size_t>(used[u])].assign(x + col, x + col + edges);
          col += edges;
        }
      }
      key[0] = cases[c];
      std::vector<double>& misses = memo[key];
      for (std::size_t k = 0; k < objects.size(); ++k) {
        double miss = 0;
        for (int r = 0; r < 6; ++r) {
          const int col = forces + 2 * (static_cast<int>(6 * k) + r);
          miss += std::abs(x[col] - x[col + 1]);
        }
        results[c].residual[static_cast<std::size_t>(objects[k])] = miss;
        misses.push_back(miss);
      }
    }
  }

  std::vector<EquilibriumResult> solve(const std::vector<EquilibriumProblem::Role>& roles,
                                       const std::vector<int>& cases) {
    for (int c : cases)
      if (c < 0 || c >= static_cast<int>(load.size()))
        throw Error(SourceLocation{"", 0, 0, "mass_case"}, "no such mass case");
    if (roles.size() != scene.objects.size())
      throw Error(SourceLocation{"", 0, 0, "roles"}, "one role per object");
    using Role = EquilibriumProblem::Role;
    const std::size_t n = scene.objects.size();
    auto role = [&](int i) {
      const auto k = static_cast<std::size_t>(i);
      return scene.objects[k].is_static && roles[k] != Role::kGone ? Role::kFixed : roles[k];
    };
    std::vector<char> pinned(n, 0);
    for (std::size_t i = 0; i < n; ++i) pinned[i] = role(static_cast<int>(i)) == Role::kPinned;
    if (std::find(pinned.begin(), pinned.end(), 1) != pinned.end())
      for (int c : cases)
        if (static_cast<std::size_t>(c) >= reference.size() ||
            reference[static_cast<std::size_t>(c)].empty())
          throw Error(SourceLocation{"", 0, 0, "roles"},
                      "pinned objects need the reference solution (solve_reference) first");
    std::vector<char> live(patches.size(), 0);
    for (std::size_t p = 0; p < patches.size(); ++p)
      live[p] = role(patches[p].a) != Role::kGone && role(patches[p].b) != Role::kGone;
    std::vector<EquilibriumResult> results(cases.size());
    for (auto& r : results) r.residual.assign(n, 0);
    if (cases.empty()) return results;
    // Solved objects that touch form one balance; separate ones are separate LPs (a solve costs
    // more than linearly in its size).
    std::vector<char> done(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      if (done[i] || role(static_cast<int>(i)) != Role::kSolved) continue;
      std::vector<int> component{static_cast<int>(i)};
      done[i] = 1;
      for (std::size_t head = 0; head < component.size(); ++head)
        for (int p : patches_of[static_cast<std::size_t>(component[head])]) {
          if (!live[static_cast<std::size_t>(p)]) continue;
          const Patch& patch = patches[static_cast<std::size_t>(p)];
          const int other = patch.a == component[head] ? patch.b : patch.a;
          const auto o = static_cast<std::size_t>(other);
          if (done[o] || role(other) != Role::kSolved) continue;
          done[o] = 1;
          component.push_back(other);
        }
      std::sort(component.begin(), component.end());
      solve_component(component, live, pinned, cases, results);
    }
    for (auto& r : results)
      for (std::size_t i = 0; i < n; ++i)
        if (r.residual[i] > tolerance) r.cannot_rest.push_back(static_cast<int>(i));
    return results;
  }
};

EquilibriumLp::EquilibriumLp(const Scene& scene, const std::vector<ContactPatch>& patches,
                             const std::vector<double>& masses, const EquilibriumParams& params)
    : impl_(std::make_unique<Impl>(scene, patches, std::vector<std::vector<double>>{masses}, params,
                                   std::vector<Eigen::Vector2d>{})) {}
EquilibriumLp::EquilibriumLp(const Scene& scene, const std::vector<ContactPatch>& patches,
                             const std::vector<std::vector<double>>& mass_cases,
                             const EquilibriumParams& params,
                             const std::vector<Eigen::Vector2d>& tilts)
    : impl_(std::make_unique<Impl>(scene, patches, mass_cases, params, tilts)) {}
EquilibriumLp::~EquilibriumLp() = default;

EquilibriumResult EquilibriumLp::solve(const std::vector<EquilibriumProblem::Role>& roles,
                                       int mass_case) {
  return std::move(impl_->solve(roles, std::vector<int>{mass_case}).front());
}
std::vector<EquilibriumResult> EquilibriumLp::solve(
    const std::vector<EquilibriumProblem::Role>& roles, const std::vector<int>& mass_cases) {
  return impl_->solve(roles, mass_cases);
}
std::vector<EquilibriumResult> EquilibriumLp::solve_reference(const std::vector<int>& mass_cases) {
  std::vector<EquilibriumProblem::Role> roles(impl_->scene.objects.size(),
                                              EquilibriumProblem::Role::kSolved);
  impl_->reference.resize(impl_->load.size());
  for (int c : mass_cases)
    if (c >= 0 && c < static_cast<int>(impl_->load.size()))
      impl_->reference[static_cast<std::size_t>(c)].assign(impl_->patches.size(), {});
  impl_->recording = true;
  auto results = impl_->solve(roles, mass_cases);
  impl_->recording = false;
  return results;
}
int EquilibriumLp::num_mass_cases() const {
  return static_cast<int>(impl_->load.size());
}

EquilibriumResult solve_equilibrium(const EquilibriumProblem& problem,
                                    const EquilibriumParams& params) {
  EquilibriumLp lp(*problem.scene, *problem.patches, problem.masses, params);
  return lp.solve(problem.roles);
}

}  // namespace pileplan::grounding
