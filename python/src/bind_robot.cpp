// The robot: a URDF with its bimanual config, bimanual IK with a hip, forward kinematics.

#include <numbers>

#include "bindings.h"
#include "pileplan/error.h"

namespace pileplan::python {

using grounding::BimanualIkSolver;
using grounding::IkTarget;

namespace {

// A target: a 4x4 matrix or (position, quaternion) is a full pose; three numbers a position;
// {"position": p, "axis": a} a position with the hand's approach axis along a.
IkTarget target_from_python(const py::handle& v, const std::string& what) {
  if (py::isinstance<py::dict>(v)) {
    auto d = v.cast<py::dict>();
    if (!d.contains("position")) argument_error(what, "a dict target needs \"position\"");
    const Eigen::Vector3d p = vector3_from_python(d["position"], what + ".position");
    if (d.contains("axis")) {
      const Eigen::Vector3d a = vector3_from_python(d["axis"], what + ".axis");
      if (!(a.norm() > 1e-9)) argument_error(what + ".axis", "must not be zero");
      return IkTarget::position_axis(p, a.normalized());
    }
    return IkTarget::position_only(p);
  }
  bool three = false;
  if (py::isinstance<py::sequence>(v) && !py::isinstance<py::str>(v)) {
    auto a = py::array::ensure(v);
    three = a && a.ndim() == 1 && a.shape(0) == 3;
  }
  if (three) return IkTarget::position_only(vector3_from_python(v, what));
  return IkTarget::pose(pose_from_python(v, what));
}

grounding::IkOptions ik_options(const std::string& hip, std::uint64_t seed, int max_restarts,
                                double position_tolerance, double orientation_tolerance) {
  grounding::IkOptions o;
  o.hip = grounding::hip_mode_from_string(hip);
  o.seed = seed;
  if (max_restarts < 0) argument_error("max_restarts", "must not be negative");
  if (!(position_tolerance > 0)) argument_error("position_tolerance", "must be positive");
  if (!(orientation_tolerance > 0)) argument_error("orientation_tolerance", "must be positive");
  o.max_restarts = max_restarts;
  o.position_tolerance = position_tolerance;
  o.orientation_tolerance = orientation_tolerance;
  return o;
}

struct PyIkResult {
  grounding::IkResult r;
};

// Variable values from a dict (name -> value, the rest at rest) or a sequence in variable order.
Eigen::VectorXd joints_from_python(const BimanualIkSolver& s, const py::handle& v) {
  Eigen::VectorXd x = s.rest_posture();
  const auto& names = s.variable_names();
  if (py::isinstance<py::dict>(v)) {
    for (const auto& [k, val] : v.cast<py::dict>()) {
      const std::string name = py::str(k);
      const auto it = std::find(names.begin(), names.end(), name);
      if (it == names.end()) argument_error("joints[" + name + "]", "not a joint the solver moves");
      x[it - names.begin()] = val.cast<double>();
    }
    return x;
  }
  std::vector<double> q;
  try {
    q = v.cast<std::vector<double>>();
  } catch (const py::cast_error&) {
    argument_error("joints", "expected a dict (name -> value) or a sequence of numbers");
  }
  if (q.size() != names.size())
    argument_error("joints", "expected " + std::to_string(names.size()) + " values, got " +
                                 std::to_string(q.size()));
  for (std::size_t i = 0; i < q.size(); ++i) x[static_cast<Eigen::Index>(i)] = q[i];
  return x;
}

py::array_t<double> vector_to_numpy(const Eigen::VectorXd& v) {
  py::array_t<double> a(v.size());
  auto r = a.mutable_unchecked<1>();
  for (Eigen::Index i = 0; i < v.size(); ++i) r(i) = v[i];
  return a;
}

}  // namespace

void init_robot(py::module_& m) {
  py::class_<PyRobot>(m, "Robot",
                      "A robot model (URDF) and its bimanual config (JSON beside it unless "
                      "`config` names one).")
      .def(py::init([](const std::string& urdf, std::optional<std::string> config) {
             const std::string cfg =
                 config ? *config : grounding::BimanualConfig::default_path_for(urdf);
             return PyRobot{urdf, cfg, grounding::RobotModel::from_urdf_file(urdf),
                            grounding::BimanualConfig::from_json_file(cfg)};
           }),
           py::arg("urdf"), py::arg("config") = py::none())
      .def_readonly("urdf", &PyRobot::urdf)
      .def_readonly("config_path", &PyRobot::config_path)
      .def_property_readonly("name", [](const PyRobot& r) { return r.model.name(); })
      .def_property_readonly("links", [](const PyRobot& r) { return r.model.link_names(); })
      .def_property_readonly("joints",
                             [](const PyRobot& r) {
                               std::vector<std::string> n;
                               for (const auto& j : r.model.joints()) n.push_back(j.name);
                               return n;
                             })
      .def_property_readonly("base_frame", [](const PyRobot& r) { return r.config.base_frame; })
      .def(
          "ik_variables",
          [](const PyRobot& r, const std::string& hip) {
            grounding::IkOptions o;
            o.hip = grounding::hip_mode_from_string(hip);
            return BimanualIkSolver(r.model, r.config, o).variable_names();
          },
          py::arg("hip") = "yaw", "the joints ik() solves for, in the order of joint_values")
      .def(
          "ik",
          [](const PyRobot& r, const py::handle& left, const py::handle& right,
             const std::string& hip, const py::object& initial, std::uint64_t seed,
             int max_restarts, double position_tolerance, double orientation_tolerance) {
            const IkTarget l = target_from_python(left, "left");
            const IkTarget rt = target_from_python(right, "right");
            BimanualIkSolver solver(
                r.model, r.config,
                ik_options(hip, seed, max_restarts, position_tolerance, orientation_tolerance));
            std::optional<Eigen::VectorXd> x0;
            if (!initial.is_none()) x0 = joints_from_python(solver, initial);
            py::gil_scoped_release release;
            return PyIkResult{x0 ? solver.solve(l, rt, *x0) : solver.solve(l, rt)};
          },
          py::arg("left"), py::arg("right"), py::arg("hip") = "yaw",
          py::arg("initial") = py::none(), py::arg("seed") = 1,
          py::arg("max_restarts") = grounding::IkOptions{}.max_restarts,
          py::arg("position_tolerance") = grounding::IkOptions{}.position_tolerance,
          py::arg("orientation_tolerance") = grounding::IkOptions{}.orientation_tolerance,
          "Both hands at once over the hip and both arms (targets in the robot base frame): "
          "a 4x4 matrix or (position, quaternion (w, x, y, z)) is a pose, three numbers a "
          "position, {\"position\": p, \"axis\": a} a position with the approach axis.")
      .def(
          "fk",
          [](const PyRobot& r, const py::handle& joints, const std::string& hip) {
            grounding::IkOptions o;
            o.hip = grounding::hip_mode_from_string(hip);
            BimanualIkSolver solver(r.model, r.config, o);
            const Eigen::VectorXd x = joints_from_python(solver, joints);
            py::dict d;
            d["left"] = to_numpy(solver.left_pose(x));
            d["right"] = to_numpy(solver.right_pose(x));
            return d;
          },
          py::arg("joints"), py::arg("hip") = "yaw",
          "Both hands' poses (4x4, base frame) for joint values: a dict name -> value (the "
          "others at rest) or a sequence in ik_variables() order.")
      .def("__repr__",
           [](const PyRobot& r) { return "<Robot " + r.model.name() + " from " + r.urdf + ">"; });

  py::class_<PyIkResult>(m, "IkResult", "A bimanual IK solution (or the best attempt).")
      .def_property_readonly(
          "feasible", [](const PyIkResult& x) { return x.r.feasible; },
          "both hands within the tolerances, joints within their limits")
      .def_property_readonly("joint_names", [](const PyIkResult& x) { return x.r.joint_names; })
      .def_property_readonly("joint_values",
                             [](const PyIkResult& x) { return vector_to_numpy(x.r.joint_values); })
      .def_property_readonly(
          "joints",
          [](const PyIkResult& x) {
            py::dict d;
            for (std::size_t i = 0; i < x.r.joint_names.size(); ++i)
              d[py::str(x.r.joint_names[i])] = x.r.joint_values[static_cast<Eigen::Index>(i)];
            return d;
          },
          "name -> value")
      .def_property_readonly(
          "left_residual",
          [](const PyIkResult& x) {
            return py::make_tuple(x.r.left.position, x.r.left.orientation);
          },
          "(position [m], orientation [rad])")
      .def_property_readonly("right_residual",
                             [](const PyIkResult& x) {
                               return py::make_tuple(x.r.right.position, x.r.right.orientation);
                             })
      .def_property_readonly("iterations", [](const PyIkResult& x) { return x.r.iterations; })
      .def_property_readonly("restarts", [](const PyIkResult& x) { return x.r.restarts; })
      .def_property_readonly("seconds", [](const PyIkResult& x) { return x.r.seconds; })
      .def_property_readonly("status", [](const PyIkResult& x) { return x.r.status; })
      .def("__bool__", [](const PyIkResult& x) { return x.r.feasible; })
      .def("__repr__", [](const PyIkResult& x) {
        return std::string("<IkResult ") + (x.r.feasible ? "feasible" : "infeasible") + ", " +
               std::to_string(x.r.restarts) + " restarts>";
      });
}

}  // namespace pileplan::python
