// Shared pieces of the extension module _pileplan: one init function per area of the library,
// the conversions between numpy and Eigen poses, and the types more than one area passes around.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
// In every file: the STL casters must be the same in all of them (one definition rule).
#include <pybind11/stl.h>

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "pileplan/grounding/bimanual_ik.h"
#include "pileplan/grounding/robot_model.h"
#include "pileplan/grounding/support_analysis.h"
#include "pileplan/grounding/support_graph.h"

namespace pileplan::python {

namespace py = pybind11;

void init_errors(py::module_& m);
void init_scene(py::module_& m);
void init_support(py::module_& m);
void init_planning(py::module_& m);
void init_robot(py::module_& m);
void init_perception(py::module_& m);
void init_monitoring(py::module_& m);
void init_simulation(py::module_& m);

// A support graph as Python sees it: the graph, and what `pileplan support --format json`
// writes beside it (the parameters that made it, eq's objects that cannot be at rest).
struct PySupportGraph {
  grounding::SupportGraph graph;
  std::optional<grounding::SupportParams> params;
  std::vector<std::string> unstable;
  std::vector<grounding::SupportEdge> held_falls;  // eq: what a safe lift would still drop
  std::vector<grounding::SupportEdge> grounded;    // eq: what a surface holds only through others

  // The graph to plan with (planning_graph of support_analysis.h).
  grounding::SupportGraph planning_graph() const;

  // Made by the eq strategy: its JSON names the objects that cannot be at rest.
  bool equilibrium() const {
    return params && params->strategy == grounding::SupportStrategy::kEquilibrium;
  }
};

// A robot model with its bimanual config, read once and used by ik(), fk() and plan_scene().
struct PyRobot {
  std::string urdf, config_path;
  grounding::RobotModel model;
  grounding::BimanualConfig config;
};

// The keyword arguments of support_graph() (and of plan_scene(), sim functions) as parameters;
// unknown names and bad values raise pileplan.Error naming the argument.
grounding::SupportParams support_params(const std::string& strategy, bool ud,
                                        const py::kwargs& extra);
// The names support_params() accepts besides strategy and ud, for the functions that pass them
// on.
const std::vector<std::string>& support_param_names();

// A 4×4 homogeneous matrix (a new numpy array).
py::array_t<double> to_numpy(const Eigen::Isometry3d& pose);
// A pose from a 4×4 matrix or a (position, quaternion) pair, the quaternion as (w, x, y, z)
// like the scene files. `what` names the argument in errors.
Eigen::Isometry3d pose_from_python(const py::handle& value, const std::string& what);
// A 3-vector from any sequence of three numbers.
Eigen::Vector3d vector3_from_python(const py::handle& value, const std::string& what);

// Raises pileplan.Error (the C++ pileplan::Error carries field `field`).
[[noreturn]] void argument_error(const std::string& field, const std::string& message);

// Reads a file path or, when `text_or_path` looks like PDDL text (its first non-blank
// character is '(' or ';'), returns it as is with `source` as its name.
std::pair<std::string, std::string> pddl_text(const std::string& text_or_path,
                                              const std::string& source);

}  // namespace pileplan::python
