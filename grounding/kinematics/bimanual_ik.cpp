// Bimanual IK as an Ipopt TNLP. The problem over the free joints x (bounds = joint limits):
//
//   min  1/2 |r(x)|^2 + 1/2 w |x - x_rest|^2
//
// where r stacks both hands' residuals, each scaled by its tolerance so that "1" means "at the
// tolerance": position (p - p*) / tol_p; orientation (R e_i - R* e_i) / (sqrt(2) tol_o) for the
// three axes e_i (|.|^2 = 4 (1 - cos angle) ~ 2 angle^2, smooth, its only minimum at the
// target); approach axis (R a - a*) / tol_o. The derivatives are analytic (geometric Jacobian,
// d(R v)/dq = -[R v]x J_omega); the Hessian is the Gauss-Newton one, J^T J + w I.
//
// Each start is seeded by projected Levenberg-Marquardt steps on the same objective (cheap);
// Ipopt then solves the bound-constrained problem from seeds that came close, and its answer
// is what is reported. docs/kinematics.md describes the whole procedure.
//
// Clearance: a solution counts only when its closest link pair (FCL, RobotClearance) keeps
// min_clearance. Most targets' first solution does, so distances are not part of the problem
// until a solution collides; from then on every pair closer than min_clearance + margin adds a
// residual row (margin - d) / tol_p with the gradient of d from the witness points' Jacobians,
// a one-sided penalty that pushes the links apart and is zero once they are clear
// (ClearanceMethod::kRepair). With kConstraints, Ipopt solves again from a colliding solution
// with d_k(x) >= min_clearance as general inequality constraints for the pairs near it.
#include "pileplan/grounding/bimanual_ik.h"

#include <coin/IpDenseVector.hpp>
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpIpoptData.hpp>
#include <coin/IpIteratesVector.hpp>
#include <coin/IpRegOptions.hpp>
#include <coin/IpTNLP.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <set>

#include "pileplan/error.h"

namespace pileplan::grounding {

IkTarget IkTarget::pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  IkTarget t;
  t.kind = Kind::kPose;
  t.position = p;
  t.orientation = q.normalized();
  return t;
}

IkTarget IkTarget::pose(const Eigen::Isometry3d& t) {
  return pose(t.translation(), Eigen::Quaterniond(t.linear()));
}

IkTarget IkTarget::position_only(const Eigen::Vector3d& p) {
  IkTarget t;
  t.kind = Kind::kPosition;
  t.position = p;
  return t;
}

IkTarget IkTarget::position_axis(const Eigen::Vector3d& p, const Eigen::Vector3d& axis) {
  IkTarget t;
  t.kind = Kind::kPositionAxis;
  t.position = p;
  t.axis = axis.normalized();
  return t;
}

namespace {

// kConstraints: Ipopt runs per colliding solution (each may add pairs to the set).
constexpr int kConstrainedRuns = 3;

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

int residual_rows(const IkTarget& t) {
  switch (t.kind) {
    case IkTarget::Kind::kPose:
      return 12;
    case IkTarget::Kind::kPosition:
      return 3;
    case IkTarget::Kind::kPositionAxis:
      return 6;
  }
  return 3;
}

void check_target(const IkTarget& t, const char* hand) {
  bool ok = t.position.allFinite();
  if (t.kind == IkTarget::Kind::kPose)
    ok = ok && t.orientation.coeffs().allFinite() && t.orientation.norm() > 1e-9;
  if (t.kind == IkTarget::Kind::kPositionAxis)
    ok = ok && t.axis.allFinite() && t.axis.norm() > 1e-9;
  if (!ok)
    throw Error(std::string(hand) + " target: position, orientation and axis must be finite " +
                "(and the quaternion and axis non-zero)");
}

// Uniform in [0, 1) from 53 random bits: the same numbers on every standard library.
double uniform01(std::mt19937_64& g) {
  return static_cast<double>(g() >> 11) * 0x1.0p-53;
}

const char* status_name(Ipopt::ApplicationReturnStatus s) {
  using namespace Ipopt;
  switch (s) {
    case Solve_Succeeded:
      return "Solve_Succeeded";
    case Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Diverging_Iterates:
      return "Diverging_Iterates";
    case User_Requested_Stop:
      return "User_Requested_Stop";
    case Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Restoration_Failed:
      return "Restoration_Failed";
    case Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Invalid_Option:
      return "Invalid_Option";
    case Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Insufficient_Memory:
      return "Insufficient_Memory";
    case Internal_Error:
      return "Internal_Error";
  }
  return "Unknown_Status";
}

}  // namespace

// ---------------------------------------------------------------------------------------------

class BimanualIkSolver::Impl {
 public:
  // One hand: its chain and where each chain joint's value comes from.
  struct Hand {
    KinematicChain chain;
    std::vector<int> variable;  // per chain joint: index into x, or -1 (held at `held`)
    Eigen::VectorXd held;       // per chain joint: the value of a held joint
    Eigen::Vector3d approach_axis = Eigen::Vector3d::UnitZ();
  };

  Impl(const RobotModel& model, const BimanualConfig& config, const IkOptions& options);

  Eigen::VectorXd chain_values(const Hand& h, const Eigen::VectorXd& x) const {
    Eigen::VectorXd q = h.held;
    for (int k = 0; k < q.size(); ++k)
      if (h.variable[static_cast<std::size_t>(k)] >= 0)
        q[k] = x[h.variable[static_cast<std::size_t>(k)]];
    return q;
  }

  Eigen::Isometry3d pose(const Hand& h, const Eigen::VectorXd& x) const {
    return h.chain.forward(chain_values(h, x));
  }

  // Scaled residuals of one hand into r/J from `row` on.
  void hand_residual(const Hand& h, const IkTarget& t, const Eigen::VectorXd& x, Eigen::VectorXd& r,
                     Eigen::MatrixXd* jac, int row) const {
    Eigen::Isometry3d tip;
    KinematicChain::Jacobian jc;
    h.chain.forward_and_jacobian(chain_values(h, x), tip, jc);
    Eigen::Matrix<double, 6, Eigen::Dynamic> jx = Eigen::MatrixXd::Zero(6, n_);
    for (int k = 0; k < jc.cols(); ++k)
      if (h.variable[static_cast<std::size_t>(k)] >= 0)
        jx.col(h.variable[static_cast<std::size_t>(k)]) += jc.col(k);

    const double sp = 1.0 / opt_.position_tolerance;
    r.segment<3>(row) = sp * (tip.translation() - t.position);
    if (jac) jac->block(row, 0, 3, n_) = sp * jx.topRows<3>();
    row += 3;
    const Eigen::Matrix3d rot = tip.linear();
    if (t.kind == IkTarget::Kind::kPose) {
      const double so = 1.0 / (std::sqrt(2.0) * opt_.orientation_tolerance);
      const Eigen::Matrix3d goal = t.orientation.toRotationMatrix();
      for (int i = 0; i < 3; ++i, row += 3) {
        r.segment<3>(row) = so * (rot.col(i) - goal.col(i));
        if (jac) jac->block(row, 0, 3, n_) = -so * skew(rot.col(i)) * jx.bottomRows<3>();
      }
    } else if (t.kind == IkTarget::Kind::kPositionAxis) {
      const double so = 1.0 / opt_.orientation_tolerance;
      const Eigen::Vector3d a = rot * h.approach_axis;
      r.segment<3>(row) = so * (a - t.axis);
      if (jac) jac->block(row, 0, 3, n_) = -so * skew(a) * jx.bottomRows<3>();
    }
  }

  // Residual vector (and Jacobian) of both hands for the current targets, and the clearance
  // rows once they are on.
  void residual(const Eigen::VectorXd& x, Eigen::VectorXd& r, Eigen::MatrixXd* jac) const {
    const int ml = residual_rows(*target_l_), m = ml + residual_rows(*target_r_);
    std::vector<RobotClearance::Near> near;
    if (clearance_rows_) near = clearance_->near(x, clearance_goal());
    const int rows = m + static_cast<int>(near.size());
    r.resize(rows);
    if (jac) jac->resize(rows, n_);
    hand_residual(left_, *target_l_, x, r, jac, 0);
    hand_residual(right_, *target_r_, x, r, jac, ml);
    const double s = 1.0 / opt_.position_tolerance;
    for (std::size_t k = 0; k < near.size(); ++k) {
      const int row = m + static_cast<int>(k);
      r[row] = s * (clearance_goal() - near[k].pair.distance);
      if (jac) jac->row(row) = -s * near[k].gradient.transpose();
    }
  }

  // The clearance the penalty rows aim at: a little more than what a solution must keep, so
  // that the rows' minimum lies on the feasible side.
  double clearance_goal() const { return opt_.min_clearance + 0.005; }
  bool checks_clearance() const { return clearance_ != nullptr; }
  // The closest pair at x (infinite when clearance is not checked).
  ClearancePair closest(const Eigen::VectorXd& x) const {
    return clearance_ ? clearance_->closest(x) : ClearancePair{};
  }
  std::size_t too_close(const Eigen::VectorXd& x) const {
    return clearance_ ? clearance_->near(x, opt_.min_clearance).size() : 0;
  }
  bool clear(const Eigen::VectorXd& x) const {
    return !clearance_ || clearance_->keeps(x, opt_.min_clearance);
  }

  double cost(const Eigen::VectorXd& x, const Eigen::VectorXd& r) const {
    return 0.5 * r.squaredNorm() + 0.5 * opt_.rest_weight * (x - rest_).squaredNorm();
  }

  HandResidual measure(const Hand& h, const IkTarget& t, const Eigen::VectorXd& x) const {
    const Eigen::Isometry3d tip = pose(h, x);
    HandResidual res;
    res.position = (tip.translation() - t.position).norm();
    if (t.kind == IkTarget::Kind::kPose) {
      res.orientation = Eigen::Quaterniond(tip.linear()).angularDistance(t.orientation);
    } else if (t.kind == IkTarget::Kind::kPositionAxis) {
      const Eigen::Vector3d a = tip.linear() * h.approach_axis;
      res.orientation = std::atan2(a.cross(t.axis).norm(), a.dot(t.axis));
    }
    return res;
  }

  bool within(const HandResidual& h, double fraction = 1.0) const {
    return h.position <= fraction * opt_.position_tolerance &&
           h.orientation <= fraction * opt_.orientation_tolerance;
  }

  // Both hands within stop_fraction of the tolerances at x, and the clearance kept (the early
  // stop of Ipopt).
  bool close_enough(const Eigen::VectorXd& x) const {
    return within(measure(left_, *target_l_, x), opt_.stop_fraction) &&
           within(measure(right_, *target_r_, x), opt_.stop_fraction) && clear(x);
  }

  Eigen::VectorXd clamp(const Eigen::VectorXd& x) const { return x.cwiseMax(lo_).cwiseMin(hi_); }

  // Projected Levenberg-Marquardt (Marquardt's diagonal scaling) from x: the seed of Ipopt.
  Eigen::VectorXd levenberg_marquardt(Eigen::VectorXd x) const;
  // A link pair by name (b may be an obstacle), as RobotClearance reports it.
  using PairKey = std::pair<std::string, std::string>;
  // One Ipopt solve from x0; returns the (clamped) solution and adds Ipopt's iterations. With
  // `constraints`, those pairs' distances are inequality constraints of the problem.
  Eigen::VectorXd ipopt(const Eigen::VectorXd& x0, int& iterations, std::string& status,
                        const std::vector<PairKey>* constraints = nullptr);
  void set_ipopt_options(Ipopt::IpoptApplication& app, bool constrained) const;

  // kConstraints: pairs closer than this at the start of a constrained run become its
  // constraints (a margin, so that a pair the solve brings closer is usually in the set) ...
  double constraint_activation() const { return opt_.min_clearance + 0.02; }
  // ... each kept this far apart (a little more than min_clearance: Ipopt meets inequality
  // constraints only to its constr_viol_tol) ...
  double constraint_bound() const { return opt_.min_clearance + 0.001; }
  // ... and measured up to this distance; a constrained pair further apart counts as this far
  // (gradient 0), which leaves the constraint inactive where it is not near its bound.
  double constraint_cap() const { return opt_.min_clearance + 0.05; }

  IkResult solve(const IkTarget& l, const IkTarget& r, const Eigen::VectorXd& initial);

  int n_ = 0;
  IkOptions opt_;
  Hand left_, right_;
  std::vector<std::string> names_;
  Eigen::VectorXd lo_, hi_, rest_;
  const IkTarget* target_l_ = nullptr;
  const IkTarget* target_r_ = nullptr;
  std::unique_ptr<RobotClearance> clearance_;  // null: not checked
  bool clearance_rows_ = false;                // the penalty rows are part of the problem
  std::vector<std::string> hand_links_[2];     // left, right
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app_;
  Ipopt::SmartPtr<Ipopt::TNLP> nlp_;  // an IkNlp, reused by every solve
  // kConstraints: the constrained runs have their own application (their number of
  // constraints changes from run to run, so they cannot reuse the unconstrained structure).
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app_c_;
  Ipopt::SmartPtr<Ipopt::TNLP> nlp_c_;
  bool optimized_once_ = false;
};

namespace {

// The TNLP over the free joints: bounds only (m = 0), or, for a constrained run of
// ClearanceMethod::kConstraints, the distances of a fixed set of link pairs as inequality
// constraints d_k(x) >= bound.
class IkNlp : public Ipopt::TNLP {
 public:
  using Index = Ipopt::Index;
  using Number = Ipopt::Number;
  using PairKey = BimanualIkSolver::Impl::PairKey;

  explicit IkNlp(BimanualIkSolver::Impl& p) : p_(p) {}

  void set_constraints(std::vector<PairKey> pairs, double bound, double cap) {
    pairs_ = std::move(pairs);
    bound_ = bound;
    cap_ = cap;
  }

  // Prepares a new solve from x0 (the object is reused: Ipopt's ReOptimizeTNLP keeps its
  // symbolic factorisation and algorithm objects between solves of the same structure).
  void reset(const Eigen::VectorXd& x0) {
    x0_ = x0;
    x_ = x0;
    valid_ = false;
    valid_g_ = false;
    iterations_ = 0;
    stopped_ = false;
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = p_.n_;
    m = static_cast<Index>(pairs_.size());
    nnz_jac_g = m * n;  // dense rows: every joint moves the links of most pairs
    nnz_h_lag = n * (n + 1) / 2;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = std::isfinite(p_.lo_[i]) ? p_.lo_[i] : -1e19;  // Ipopt's "no bound"
      x_u[i] = std::isfinite(p_.hi_[i]) ? p_.hi_[i] : 1e19;
    }
    for (Index k = 0; k < m; ++k) {
      g_l[k] = bound_;
      g_u[k] = 2e19;
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    for (Index i = 0; i < n; ++i) x[i] = x0_[i];
    return true;
  }

  bool eval_f(Index n, const Number* x, bool new_x, Number& obj) override {
    if (!update(n, x, new_x)) return false;
    obj = cost_;
    return std::isfinite(obj);
  }

  bool eval_grad_f(Index n, const Number* x, bool new_x, Number* grad) override {
    if (!update(n, x, new_x)) return false;
    Eigen::Map<Eigen::VectorXd>(grad, n) =
        jac_.transpose() * r_ + p_.opt_.rest_weight * (xe_ - p_.rest_);
    return true;
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    if (m == 0) return true;
    if (!update_g(n, x)) return false;
    Eigen::Map<Eigen::VectorXd>(g, m) = g_;
    return true;
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* irow, Index* jcol,
                  Number* values) override {
    if (m == 0) return true;
    if (!values) {
      for (Index k = 0, e = 0; k < m; ++k)
        for (Index i = 0; i < n; ++i, ++e) {
          irow[e] = k;
          jcol[e] = i;
        }
      return true;
    }
    if (!update_g(n, x)) return false;
    for (Index k = 0, e = 0; k < m; ++k)
      for (Index i = 0; i < n; ++i, ++e) values[e] = jac_g_(k, i);
    return true;
  }

  // Gauss-Newton Hessian of the objective (lower triangle, row-wise). The constraints' second
  // derivatives are left out (their multipliers' terms taken as 0): a distance's Hessian is
  // not available from FCL and jumps where the witness points change features; the Newton
  // step is then a Gauss-Newton step on the Lagrangian, and the constraints still hold at
  // every accepted point up to Ipopt's tolerance.
  bool eval_h(Index n, const Number* x, bool new_x, Number obj_factor, Index, const Number*, bool,
              Index, Index* irow, Index* jcol, Number* values) override {
    Index k = 0;
    if (!values) {
      for (Index i = 0; i < n; ++i)
        for (Index j = 0; j <= i; ++j, ++k) {
          irow[k] = i;
          jcol[k] = j;
        }
      return true;
    }
    if (!update(n, x, new_x)) return false;
    Eigen::MatrixXd h = jac_.transpose() * jac_;
    h.diagonal().array() += p_.opt_.rest_weight;
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j <= i; ++j, ++k) values[k] = obj_factor * h(i, j);
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    if (!stopped_) x_ = Eigen::Map<const Eigen::VectorXd>(x, n);
  }

  // Ipopt's own termination asks for KKT optimality of the whole objective, rest term
  // included, which near active joint limits takes it many short barrier steps. The question
  // here is feasibility: stop as soon as the current iterate has both hands within
  // stop_fraction of the tolerances.
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number, Number, Number, Number,
                             Number, Number, Number, Number, Index, const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = iter;
    if (mode != Ipopt::RegularMode || !ip_data || !IsValid(ip_data->curr())) return true;
    const auto* dense = dynamic_cast<const Ipopt::DenseVector*>(GetRawPtr(ip_data->curr()->x()));
    if (!dense || dense->Dim() != p_.n_) return true;
    const Eigen::VectorXd x =
        p_.clamp(Eigen::Map<const Eigen::VectorXd>(dense->ExpandedValues(), p_.n_));
    if (!p_.close_enough(x)) return true;
    x_ = x;
    stopped_ = true;
    return false;
  }

  const Eigen::VectorXd& solution() const { return x_; }
  int iterations() const { return iterations_; }
  bool stopped() const { return stopped_; }

 private:
  // Values are cached by x itself: Ipopt's new_x says whether x changed since the last call
  // of any eval_*, which would leave one cache stale when another was filled first.
  bool update(Index n, const Number* x, bool) {
    if (valid_ && xe_.size() == n && Eigen::Map<const Eigen::VectorXd>(x, n) == xe_) return true;
    xe_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    if (!xe_.allFinite()) return false;
    p_.residual(xe_, r_, &jac_);
    cost_ = p_.cost(xe_, r_);
    valid_ = true;
    return r_.allFinite() && jac_.allFinite();
  }

  // The constrained pairs' distances and gradients at x; a pair further apart than cap_ (or
  // not measured at all) counts as cap_ away, with gradient 0.
  bool update_g(Index n, const Number* x) {
    if (valid_g_ && xg_.size() == n && Eigen::Map<const Eigen::VectorXd>(x, n) == xg_) return true;
    xg_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    if (!xg_.allFinite()) return false;
    const auto m = static_cast<Eigen::Index>(pairs_.size());
    g_ = Eigen::VectorXd::Constant(m, cap_);
    jac_g_ = Eigen::MatrixXd::Zero(m, n);
    for (const auto& nr : p_.clearance_->near(xg_, cap_))
      for (Eigen::Index k = 0; k < m; ++k)
        if (pairs_[static_cast<std::size_t>(k)].first == nr.pair.a &&
            pairs_[static_cast<std::size_t>(k)].second == nr.pair.b) {
          g_[k] = nr.pair.distance;
          jac_g_.row(k) = nr.gradient.transpose();
        }
    valid_g_ = true;
    return g_.allFinite() && jac_g_.allFinite();
  }

  BimanualIkSolver::Impl& p_;
  Eigen::VectorXd x0_, x_, xe_, r_;
  Eigen::MatrixXd jac_;
  double cost_ = 0;
  bool valid_ = false;
  std::vector<PairKey> pairs_;  // the constraints of this run (none: bounds only)
  double bound_ = 0, cap_ = 0;
  Eigen::VectorXd xg_, g_;
  Eigen::MatrixXd jac_g_;
  bool valid_g_ = false;
  bool stopped_ = false;
  int iterations_ = 0;
};

}  // namespace

BimanualIkSolver::Impl::Impl(const RobotModel& model, const BimanualConfig& config,
                             const IkOptions& options)
    : opt_(options) {
  static_cast<void>(ipopt_wall_timers());   // links ipopt_overheads.cpp wherever the solver is
  static_cast<void>(mumps_locked_calls());  // and mumps_lock.cpp
  if (!(opt_.position_tolerance > 0) || !(opt_.orientation_tolerance > 0))
    throw Error("IK tolerances must be positive");
  if (opt_.max_restarts < 0 || opt_.max_iterations < 1 || opt_.seed_iterations < 0)
    throw Error("IK: max_restarts and seed_iterations must be >= 0, max_iterations >= 1");
  if (!(opt_.rest_weight >= 0)) throw Error("IK: rest_weight must be >= 0");
  if (!(opt_.stop_fraction > 0 && opt_.stop_fraction <= 1))
    throw Error("IK: stop_fraction must be in (0, 1]");

  auto need_link = [&](const std::string& name, const char* field) {
    if (name.empty()) throw Error(std::string("IK config: ") + field + " is not set");
    if (!model.has_link(name))
      throw Error(SourceLocation{model.source(), 0, 0, {}},
                  std::string("IK config: ") + field + " '" + name + "' is not a link of robot '" +
                      model.name() + "'");
  };
  need_link(config.base_frame, "base_frame");
  need_link(config.left_end_effector, "left_end_effector");
  need_link(config.right_end_effector, "right_end_effector");
  if (config.left_end_effector == config.right_end_effector)
    throw Error("IK config: the left and right end effectors must be different links");

  const std::vector<std::pair<std::string, const char*>> hip_fields = {
      {config.hip_pitch, "hip pitch"}, {config.hip_roll, "hip roll"}, {config.hip_yaw, "hip yaw"}};
  std::set<std::string> hip, free_hip;
  for (const auto& [name, field] : hip_fields) {
    if (name.empty()) continue;
    if (!model.has_joint(name) || !model.joint(name).movable())
      throw Error(SourceLocation{model.source(), 0, 0, {}},
                  std::string("IK config: ") + field + " '" + name +
                      "' is not a movable joint of robot '" + model.name() + "'");
    hip.insert(name);
  }
  if (config.hip_yaw.empty()) throw Error("IK config: the hip yaw joint is not set");
  free_hip.insert(config.hip_yaw);
  if (opt_.hip == HipMode::kFull)
    for (const auto& [name, field] : hip_fields)
      if (!name.empty()) free_hip.insert(name);

  for (const auto& [name, value] : config.rest_posture)
    if (!model.has_joint(name) || !std::isfinite(value))
      throw Error("IK config: rest_posture names '" + name + "', not a joint of robot '" +
                  model.name() + "' (or its value is not finite)");
  auto rest_of = [&](const RobotJoint& j) {
    auto it = config.rest_posture.find(j.name);
    const double v = it == config.rest_posture.end() ? 0.0 : it->second;
    return std::clamp(v, j.lower, j.upper);
  };

  left_.chain = model.chain(config.base_frame, config.left_end_effector);
  right_.chain = model.chain(config.base_frame, config.right_end_effector);
  left_.approach_axis = config.left_approach_axis.normalized();
  right_.approach_axis = config.right_approach_axis.normalized();

  // Variables: the free hip joints (pitch, roll, yaw order), then the other joints of the
  // left chain, then those of the right chain; a joint in both chains appears once.
  for (const auto& [name, field] : hip_fields) {
    if (name.empty()) continue;
    const auto& ln = left_.chain.joint_names();
    const auto& rn = right_.chain.joint_names();
    if (std::find(ln.begin(), ln.end(), name) == ln.end() ||
        std::find(rn.begin(), rn.end(), name) == rn.end())
      throw Error(std::string("IK config: ") + field + " '" + name +
                  "' is not on the chains from base_frame to both end effectors");
    if (free_hip.count(name)) names_.push_back(name);
  }
  for (const Hand* h : {&left_, &right_})
    for (const auto& name : h->chain.joint_names())
      if (!hip.count(name) && std::find(names_.begin(), names_.end(), name) == names_.end())
        names_.push_back(name);
  n_ = static_cast<int>(names_.size());
  lo_.resize(n_);
  hi_.resize(n_);
  rest_.resize(n_);
  for (int i = 0; i < n_; ++i) {
    const RobotJoint& j = model.joint(names_[static_cast<std::size_t>(i)]);
    lo_[i] = j.lower;
    hi_[i] = j.upper;
    rest_[i] = rest_of(j);
  }
  for (Hand* h : {&left_, &right_}) {
    const auto& cn = h->chain.joint_names();
    h->variable.assign(cn.size(), -1);
    h->held = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(cn.size()));
    for (std::size_t k = 0; k < cn.size(); ++k) {
      auto it = std::find(names_.begin(), names_.end(), cn[k]);
      if (it != names_.end())
        h->variable[k] = static_cast<int>(it - names_.begin());
      else
        h->held[static_cast<Eigen::Index>(k)] = rest_of(model.joint(cn[k]));
    }
  }

  for (int side = 0; side < 2; ++side) {
    const std::string& ee = side == 0 ? config.left_end_effector : config.right_end_effector;
    for (const auto& link : model.link_names())
      if (model.chain(ee, link).dof() == 0) hand_links_[side].push_back(link);
  }
  if (!(opt_.min_clearance >= 0) || !std::isfinite(opt_.min_clearance))
    throw Error("IK: min_clearance must be a distance >= 0");
  if (opt_.avoid_collisions && !model.link_shapes().empty()) {
    std::map<std::string, double> held;
    for (const auto& j : model.joints())
      if (j.movable()) held[j.name] = rest_of(j);
    clearance_ = std::make_unique<RobotClearance>(model, config.base_frame, names_, held, rest_,
                                                  opt_.min_clearance, config.collision_ignore);
  }

  app_ = IpoptApplicationFactory();
  set_ipopt_options(*app_, false);
  if (clearance_ && opt_.clearance_method == ClearanceMethod::kConstraints) {
    app_c_ = IpoptApplicationFactory();
    set_ipopt_options(*app_c_, true);
  }
}

void BimanualIkSolver::Impl::set_ipopt_options(Ipopt::IpoptApplication& app,
                                               bool constrained) const {
  auto& o = *app.Options();
  o.SetIntegerValue("print_level", opt_.verbose ? 5 : 0);
  o.SetStringValue("sb", opt_.verbose ? "no" : "yes");  // Ipopt's banner
  o.SetStringValue("hessian_approximation", "exact");   // the Gauss-Newton Hessian above
  o.SetIntegerValue("max_iter", opt_.max_iterations);
  o.SetNumericValue("tol", 1e-7);
  o.SetNumericValue("acceptable_tol", 1e-4);
  o.SetIntegerValue("acceptable_iter", 5);
  // Monotone barrier updates need one linear solve per iteration; the adaptive strategy's
  // quality function needs several, and each MUMPS call has a fixed cost that dominates here.
  o.SetStringValue("mu_strategy", "monotone");
  // Second-order corrections are for constraints: none without them, Ipopt's default with.
  if (!constrained) o.SetIntegerValue("max_soc", 0);
  o.SetIntegerValue("mumps_mem_percent", 5);
  o.SetIntegerValue("mumps_permuting_scaling", 0);
  o.SetIntegerValue("mumps_scaling", 0);
  // The seed is usually close to a solution: do not push it far into the interior.
  o.SetNumericValue("bound_push", 1e-6);
  o.SetNumericValue("bound_frac", 1e-6);
  o.SetNumericValue("mu_init", 1e-4);
  for (const auto& [name, value] : opt_.ipopt_options) {
    const Ipopt::SmartPtr<const Ipopt::RegisteredOption> reg = app.RegOptions()->GetOption(name);
    if (!IsValid(reg)) throw Error("IK: '" + name + "' is not an Ipopt option");
    bool ok = false;
    try {
      std::size_t used = 0;
      if (reg->Type() == Ipopt::OT_Number) {
        const double v = std::stod(value, &used);
        ok = used == value.size() && o.SetNumericValue(name, v);
      } else if (reg->Type() == Ipopt::OT_Integer) {
        const int v = std::stoi(value, &used);
        ok = used == value.size() && o.SetIntegerValue(name, v);
      } else {
        ok = o.SetStringValue(name, value);
      }
    } catch (const std::exception&) {
      ok = false;
    }
    if (!ok)
      throw Error("IK: Ipopt option '" + name + "' does not accept the value '" + value + "'");
  }
  // An empty options file name: never read an ipopt.opt lying in the working directory.
  if (app.Initialize(std::string()) != Ipopt::Solve_Succeeded)
    throw Error("IK: Ipopt rejected its options (check the ipopt_*_options given)");
}

Eigen::VectorXd BimanualIkSolver::Impl::levenberg_marquardt(Eigen::VectorXd x) const {
  x = clamp(x);
  Eigen::VectorXd r, r_new;
  Eigen::MatrixXd jac;
  residual(x, r, &jac);
  double c = cost(x, r), mu = 1e-3;
  for (int it = 0; it < opt_.seed_iterations; ++it) {
    Eigen::MatrixXd h = jac.transpose() * jac;
    h.diagonal().array() += opt_.rest_weight;
    const Eigen::VectorXd g = jac.transpose() * r + opt_.rest_weight * (x - rest_);
    // Joints at a limit that the gradient pushes further out stay there for this step
    // (projected Newton); the others take the damped Gauss-Newton step.
    std::vector<int> free;
    for (int i = 0; i < n_; ++i)
      if (!((x[i] <= lo_[i] && g[i] > 0) || (x[i] >= hi_[i] && g[i] < 0))) free.push_back(i);
    const auto nf = static_cast<Eigen::Index>(free.size());
    Eigen::MatrixXd hf(nf, nf);
    Eigen::VectorXd gf(nf);
    for (Eigen::Index a = 0; a < nf; ++a) {
      gf[a] = g[free[a]];
      for (Eigen::Index b = 0; b < nf; ++b) hf(a, b) = h(free[a], free[b]);
    }
    bool accepted = false;
    while (!accepted && mu < 1e10 && nf > 0) {
      Eigen::MatrixXd a = hf;
      a.diagonal() += mu * hf.diagonal();
      const Eigen::VectorXd df = a.ldlt().solve(gf);
      Eigen::VectorXd x_new = x;
      for (Eigen::Index k = 0; k < nf; ++k) x_new[free[k]] -= df[k];
      x_new = clamp(x_new);
      residual(x_new, r_new, nullptr);
      const double c_new = cost(x_new, r_new);
      if (std::isfinite(c_new) && c_new < c) {
        const double step = (x_new - x).norm();
        x = x_new;
        c = c_new;
        mu = std::max(mu * 0.3, 1e-12);
        accepted = true;
        // Converged; a small gain alone is no criterion, since the damping slows the motion
        // along the redundant directions towards the rest posture.
        if (step < 1e-9) return x;
      } else {
        mu *= 10;
      }
    }
    if (!accepted) break;
    residual(x, r, &jac);
  }
  return x;
}

Eigen::VectorXd BimanualIkSolver::Impl::ipopt(const Eigen::VectorXd& x0, int& iterations,
                                              std::string& status,
                                              const std::vector<PairKey>* constraints) {
  IkNlp* nlp = nullptr;
  Ipopt::ApplicationReturnStatus s;
  if (constraints) {
    if (!IsValid(nlp_c_)) nlp_c_ = new IkNlp(*this);
    nlp = static_cast<IkNlp*>(GetRawPtr(nlp_c_));
    nlp->set_constraints(*constraints, constraint_bound(), constraint_cap());
    nlp->reset(x0);
    s = app_c_->OptimizeTNLP(nlp_c_);  // a new structure whenever the set changes
  } else {
    if (!IsValid(nlp_)) nlp_ = new IkNlp(*this);
    nlp = static_cast<IkNlp*>(GetRawPtr(nlp_));
    nlp->reset(x0);
    s = optimized_once_ ? app_->ReOptimizeTNLP(nlp_) : app_->OptimizeTNLP(nlp_);
    optimized_once_ = true;
  }
  status = nlp->stopped() ? "Feasible_Within_Tolerance" : status_name(s);
  iterations += nlp->iterations();
  // Ipopt relaxes bounds by ~1e-8; the reported joints never leave the limits.
  return clamp(nlp->solution());
}

IkResult BimanualIkSolver::Impl::solve(const IkTarget& l, const IkTarget& r,
                                       const Eigen::VectorXd& initial) {
  const auto t0 = std::chrono::steady_clock::now();
  check_target(l, "left");
  check_target(r, "right");
  if (initial.size() != n_ || !initial.allFinite())
    throw Error("IK: the initial configuration needs " + std::to_string(n_) + " finite values");
  target_l_ = &l;
  target_r_ = &r;

  IkResult best;
  best.joint_names = names_;
  std::mt19937_64 rng(opt_.seed);  // re-seeded per solve: results do not depend on history
  Eigen::VectorXd r_vec;
  auto residual_cost = [&](const Eigen::VectorXd& x) {
    residual(x, r_vec, nullptr);
    return 0.5 * r_vec.squaredNorm();
  };
  // Ipopt from a seed; keeps the answer in `best` if it is feasible or closer than the answers
  // so far, and tells whether it is feasible.
  double best_cost = std::numeric_limits<double>::infinity();
  clearance_rows_ = false;
  bool collided = false;  // the last Ipopt solve reached both targets, but not clear: at
                          // collided_at
  Eigen::VectorXd collided_at;
  auto run_ipopt = [&](const Eigen::VectorXd& seed,
                       const std::vector<PairKey>* constraints = nullptr) {
    std::string status;
    const Eigen::VectorXd x = ipopt(seed, best.iterations, status, constraints);
    const HandResidual hl = measure(left_, l, x), hr = measure(right_, r, x);
    const bool reached = within(hl) && within(hr);
    const bool ok = reached && clear(x);
    collided = reached && !ok;
    if (collided) collided_at = x;
    // Clear answers first; of those that reach but collide, the one with the fewest pairs too
    // close (what is in the way of a step is then as little as can be seen).
    const double c = residual_cost(x) + (collided ? 1.0 + static_cast<double>(too_close(x)) : 0.0);
    // A constrained run that lost the targets is a failed repair of the reached answer it
    // started from, which stays the closer miss (it says what is in the way).
    const bool candidate = reached || !constraints;
    if (ok || (candidate && c < best_cost)) {
      best_cost = c;
      best.joint_values = x;
      best.left = hl;
      best.right = hr;
      best.status = status;
      best.feasible = ok;
    }
    return ok;
  };
  // kConstraints: Ipopt from a reached but colliding solution x with the pairs near it as
  // constraints. Ipopt needs a fixed set per run; if its answer reaches both targets but is
  // still too close (a pair that was not in the set, or Ipopt out of iterations), the pairs
  // near that answer join the set and Ipopt solves again from it, a bounded number of times.
  auto run_constrained = [&](Eigen::VectorXd x) {
    std::vector<PairKey> set;
    for (int run = 0; run < kConstrainedRuns; ++run) {
      for (const auto& nr : clearance_->near(x, constraint_activation())) {
        PairKey key{nr.pair.a, nr.pair.b};
        if (std::find(set.begin(), set.end(), key) == set.end()) set.push_back(std::move(key));
      }
      if (run_ipopt(x, &set)) return true;
      if (!collided) return false;  // the targets are lost: the next random start
      collided = false;
      x = collided_at;
    }
    return false;
  };
  // Each start: a Levenberg-Marquardt seed. Ipopt solves from seeds that came within
  // ipopt_gate times the tolerances (every seed when seed_iterations is 0); seeds stuck
  // further away, in a local minimum, go to the next random start at once. If no start
  // succeeds, Ipopt solves from the best seed of all, and that answer is reported.
  Eigen::VectorXd best_seed = clamp(initial);
  double best_seed_cost = std::numeric_limits<double>::infinity();
  bool best_seed_tried = false;
  for (int start = 0; start <= opt_.max_restarts; ++start) {
    Eigen::VectorXd x0 = initial;
    if (start > 0)
      for (int i = 0; i < n_; ++i) {
        const double lo = std::isfinite(lo_[i]) ? lo_[i] : rest_[i] - std::numbers::pi;
        const double hi = std::isfinite(hi_[i]) ? hi_[i] : rest_[i] + std::numbers::pi;
        x0[i] = lo + (hi - lo) * uniform01(rng);
      }
    best.restarts = start;
    const Eigen::VectorXd seed = levenberg_marquardt(x0);
    const bool promising =
        opt_.seed_iterations == 0 || (within(measure(left_, l, seed), opt_.ipopt_gate) &&
                                      within(measure(right_, r, seed), opt_.ipopt_gate));
    const double c = residual_cost(seed);
    if (c < best_seed_cost) {
      best_seed_cost = c;
      best_seed = seed;
      best_seed_tried = promising;
    }
    if (promising && run_ipopt(seed)) break;
    // A start that reached both targets but not clear goes on from there with the clearance
    // rows: the nearest clear solution is often a small move of the elbow or the hip away.
    // The rows are for this repair only; the next random start explores without them.
    if (collided) {
      collided = false;
      if (opt_.clearance_method == ClearanceMethod::kConstraints) {
        if (run_constrained(collided_at)) break;
        continue;
      }
      clearance_rows_ = true;
      const Eigen::VectorXd repaired = levenberg_marquardt(collided_at);
      const bool ok = run_ipopt(repaired);
      clearance_rows_ = false;
      if (ok) break;
    }
  }
  if (!best.feasible && !best_seed_tried) run_ipopt(best_seed);
  best.clearance_checked = checks_clearance();
  if (best.clearance_checked && best.joint_values.size() == n_)
    best.clearance = closest(best.joint_values);
  clearance_rows_ = false;
  target_l_ = target_r_ = nullptr;
  best.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return best;
}

// ---------------------------------------------------------------------------------------------

BimanualIkSolver::BimanualIkSolver(const RobotModel& model, const BimanualConfig& config,
                                   const IkOptions& options)
    : impl_(std::make_unique<Impl>(model, config, options)) {}
BimanualIkSolver::~BimanualIkSolver() = default;
BimanualIkSolver::BimanualIkSolver(BimanualIkSolver&&) noexcept = default;
BimanualIkSolver& BimanualIkSolver::operator=(BimanualIkSolver&&) noexcept = default;

IkResult BimanualIkSolver::solve(const IkTarget& left, const IkTarget& right) {
  return impl_->solve(left, right, impl_->rest_);
}

IkResult BimanualIkSolver::solve(const IkTarget& left, const IkTarget& right,
                                 const Eigen::VectorXd& initial) {
  return impl_->solve(left, right, initial);
}

const std::vector<std::string>& BimanualIkSolver::variable_names() const {
  return impl_->names_;
}
int BimanualIkSolver::dof() const {
  return impl_->n_;
}
const Eigen::VectorXd& BimanualIkSolver::lower_bounds() const {
  return impl_->lo_;
}
const Eigen::VectorXd& BimanualIkSolver::upper_bounds() const {
  return impl_->hi_;
}
const Eigen::VectorXd& BimanualIkSolver::rest_posture() const {
  return impl_->rest_;
}
const IkOptions& BimanualIkSolver::options() const {
  return impl_->opt_;
}
void BimanualIkSolver::set_obstacles(std::vector<ClearanceObstacle> obstacles) {
  if (impl_->clearance_) impl_->clearance_->set_obstacles(std::move(obstacles));
}
const RobotClearance* BimanualIkSolver::clearance() const {
  return impl_->clearance_.get();
}
const std::vector<std::string>& BimanualIkSolver::left_hand_links() const {
  return impl_->hand_links_[0];
}
const std::vector<std::string>& BimanualIkSolver::right_hand_links() const {
  return impl_->hand_links_[1];
}

Eigen::Isometry3d BimanualIkSolver::left_pose(const Eigen::VectorXd& x) const {
  if (x.size() != impl_->n_) throw Error("IK: wrong number of joint values");
  return impl_->pose(impl_->left_, x);
}

Eigen::Isometry3d BimanualIkSolver::right_pose(const Eigen::VectorXd& x) const {
  if (x.size() != impl_->n_) throw Error("IK: wrong number of joint values");
  return impl_->pose(impl_->right_, x);
}

std::pair<HandResidual, HandResidual> BimanualIkSolver::residuals(const IkTarget& left,
                                                                  const IkTarget& right,
                                                                  const Eigen::VectorXd& x) const {
  if (x.size() != impl_->n_) throw Error("IK: wrong number of joint values");
  return {impl_->measure(impl_->left_, left, x), impl_->measure(impl_->right_, right, x)};
}

}  // namespace pileplan::grounding
