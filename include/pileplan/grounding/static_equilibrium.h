// Static equilibrium of a pile (after Mojtahedzadeh et al., RAS 2015): contact patches between
// touching objects, a Coulomb friction pyramid at every patch vertex, force and torque balance
// of every movable object with its weight, solved as a linear programme (COIN-OR CLP) with a
// slack per balance equation, so that an infeasible pile says which objects cannot be at rest.
// The removal test built on it (equilibrium_support.h) answers physics' own support question:
// does Y stay at rest when X is gone?
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "pileplan/grounding/scene.h"

namespace pileplan::grounding {

// Where two objects touch: a convex polygon (face contact), a segment (a lying cylinder's side,
// an edge) or a point (a sphere, a corner), in the plane through `points` with normal `normal`.
struct ContactPatch {
  int a = 0, b = 0;                     // object indices, a < b
  std::vector<Eigen::Vector3d> points;  // the patch's vertices: where contact forces act
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, from a into b (a pushes b along it)
};

struct ContactPatchParams {
  double margin = 0.01;  // δc: shapes grown by it touch
  // The faces that meet: the part of each solid within this of its side towards the other
  // [m]; what a slightly tilted face really rests on.
  double patch_depth = 0.003;
  int cylinder_sides = 16;  // the prism that stands in for a cylinder
  // Rolling resistance [m]: a round shape's line or point of contact is widened to a strip or a
  // square this far to each side, so that it resists rolling with a torque of up to this times
  // its normal force (Bullet's rolling friction is the same length). Without it a lying cylinder
  // or a ball is only neutrally balanced, and the least tilt of a contact normal rolls it.
  double rolling_resistance = 0.002;
  // A cylinder's end touches with its whole cap when it is tilted less than this [deg] against
  // the contact normal; beyond, it stands on its rim: one point (widened as above).
  double flat_cap_deg = 3;
  // A cylinder's side touches along a line when its axis is within this of square to the
  // contact normal [deg] (lying on a face); tilted further, it stands on its rim: one point
  // (widened as above). A puck tilted 50° against a box rests on its rim, not on a line.
  double side_line_deg = 10;
  bool broad_phase = true;
};

// One patch per touching pair, sorted by (a, b). Pairs of two static objects are skipped.
std::vector<ContactPatch> find_contact_patches(const Scene& scene,
                                               const ContactPatchParams& params = {});

struct EquilibriumParams {
  double friction = 0.6;         // μ
  int friction_sides = 8;        // edges of the pyramid that approximates the friction cone
  double default_density = 500;  // [kg/m³], for objects without mass or density
  // An object whose balance misses by more than this fraction of its weight (forces; torques
  // over its weight times its size) cannot be at rest.
  double tolerance = 1e-3;
  void validate() const;  // throws pileplan::Error naming the parameter
};

// Which objects of a pile can be at rest, given which objects are still there.
struct EquilibriumProblem {
  const Scene* scene = nullptr;
  const std::vector<ContactPatch>* patches = nullptr;
  std::vector<double> masses;  // per object [kg]; static objects ignored
  // Per object: in the balance (solved for), fixed (present but held as if static: outside the
  // part of the pile that can change), or gone. Static objects are always fixed. Pinned (only
  // with EquilibriumLp, after solve_reference): present, and its contacts with solved objects
  // carry exactly the reference solution's forces, so that its own balance is the reference's.
  enum class Role : unsigned char { kSolved, kFixed, kGone, kPinned };
  std::vector<Role> roles;
};

struct EquilibriumResult {
  // Per object: the balance's miss as a fraction of its weight (0 when it can be at rest;
  // 0 for objects not solved for).
  std::vector<double> residual;
  std::vector<int> cannot_rest;  // solved objects whose residual exceeds the tolerance, sorted
};

// One solve. The removal test solves the same pile many times with objects gone or fixed, and
// uses EquilibriumLp instead.
EquilibriumResult solve_equilibrium(const EquilibriumProblem& problem,
                                    const EquilibriumParams& params = {});

// The pile's contact forces, built once per friction and masses; each solve() balances only the
// solved objects, one small LP per group of touching solved ones (a fixed object is a wall that
// takes any reaction, a gone one's contacts carry nothing), so the removal test's many solves
// cost what the part of the pile that can change costs, not what the pile costs.
class EquilibriumLp {
 public:
  EquilibriumLp(const Scene& scene, const std::vector<ContactPatch>& patches,
                const std::vector<double>& masses, const EquilibriumParams& params);
  // Several sets of masses (cases) of the same pile: the LP's rows are scaled to the first, and
  // a case changes only the weights to hold, so one LP per component serves them all, each
  // solve after the first starting from the last basis.
  // `tilts`, when given, one per case: gravity tilted, as the horizontal share (x, y) of the
  // force that holds each weight up ((0, 0) upright; (s, 0): gravity leans towards -x). A pile that
  // rests only just (a board balanced on an edge) cannot rest when gravity leans a few degrees; one
  // that rests firmly can.
  EquilibriumLp(const Scene& scene, const std::vector<ContactPatch>& patches,
                const std::vector<std::vector<double>>& mass_cases, const EquilibriumParams& params,
                const std::vector<Eigen::Vector2d>& tilts = {});
  ~EquilibriumLp();
  EquilibriumLp(const EquilibriumLp&) = delete;
  EquilibriumLp& operator=(const EquilibriumLp&) = delete;

  // `roles` per object as in EquilibriumProblem; with the masses of case `mass_case`.
  EquilibriumResult solve(const std::vector<EquilibriumProblem::Role>& roles, int mass_case = 0);
  // The same roles under several mass cases: one result per entry of `mass_cases`.
  std::vector<EquilibriumResult> solve(const std::vector<EquilibriumProblem::Role>& roles,
                                       const std::vector<int>& mass_cases);
  // Solves the whole pile (every movable object solved) under these mass cases and keeps its
  // contact forces as the reference that pinned objects hold to.
  std::vector<EquilibriumResult> solve_reference(const std::vector<int>& mass_cases);
  int num_mass_cases() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pileplan::grounding
