// The extension module pileplan._pileplan. The package's __init__.py re-exports it and adds
// what is easier in Python (dicts, file-or-text arguments); docs/python.md describes the API.
#include <cmath>
#include <fstream>
#include <sstream>

#include "bindings.h"
#include "pileplan/error.h"
#include "pileplan/grounding/support_graph_io.h"
#include "pileplan/planner/instantiate.h"
#include "pileplan/planner/pddl.h"

namespace pileplan::python {

namespace {

// pileplan.Error, created once at import; kept alive by the module that owns it.
PyObject* g_error_type = nullptr;

void raise_error(const pileplan::Error& e) {
  py::object type = py::reinterpret_borrow<py::object>(g_error_type);
  py::object inst = type(e.what());
  const SourceLocation& w = e.where();
  inst.attr("message") = e.message();
  inst.attr("file") = w.file.empty() ? py::object(py::none()) : py::object(py::str(w.file));
  inst.attr("line") = w.line > 0 ? py::object(py::int_(w.line)) : py::object(py::none());
  inst.attr("column") = w.column > 0 ? py::object(py::int_(w.column)) : py::object(py::none());
  inst.attr("field") = w.field.empty() ? py::object(py::none()) : py::object(py::str(w.field));
  PyErr_SetObject(g_error_type, inst.ptr());
}

}  // namespace

void init_errors(py::module_& m) {
  static py::exception<pileplan::Error> error(m, "Error", PyExc_Exception);
  g_error_type = error.ptr();
  for (const char* a : {"message", "file", "line", "column", "field"}) error.attr(a) = py::none();
  error.doc() =
      "Bad input: a file, a field or an argument. Attributes: message, file, line, column, "
      "field (None where the error has no such position).";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const pileplan::Error& e) {
      raise_error(e);
    } catch (const grounding::ToolMissingError& e) {
      raise_error(pileplan::Error(e.what()));
    }
  });
}

[[noreturn]] void argument_error(const std::string& field, const std::string& message) {
  throw pileplan::Error(SourceLocation{"", 0, 0, field}, message);
}

py::array_t<double> to_numpy(const Eigen::Isometry3d& pose) {
  py::array_t<double> a({4, 4});
  auto r = a.mutable_unchecked<2>();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) r(i, j) = pose.matrix()(i, j);
  return a;
}

Eigen::Vector3d vector3_from_python(const py::handle& value, const std::string& what) {
  std::vector<double> v;
  try {
    v = value.cast<std::vector<double>>();
  } catch (const py::cast_error&) {
    argument_error(what, "expected three numbers");
  }
  if (v.size() != 3)
    argument_error(what, "expected three numbers, got " + std::to_string(v.size()));
  for (double x : v)
    if (!std::isfinite(x)) argument_error(what, "numbers must be finite");
  return {v[0], v[1], v[2]};
}

Eigen::Isometry3d pose_from_python(const py::handle& value, const std::string& what) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (py::isinstance<py::tuple>(value) || py::isinstance<py::list>(value)) {
    auto seq = value.cast<py::sequence>();
    if (seq.size() == 2) {
      t.translation() = vector3_from_python(seq[0], what + ".position");
      std::vector<double> q;
      try {
        q = seq[1].cast<std::vector<double>>();
      } catch (const py::cast_error&) {
        argument_error(what + ".quaternion", "expected four numbers (w, x, y, z)");
      }
      if (q.size() != 4) argument_error(what + ".quaternion", "expected four numbers (w, x, y, z)");
      Eigen::Quaterniond quat(q[0], q[1], q[2], q[3]);
      if (!std::isfinite(quat.norm()) || std::abs(quat.norm() - 1) > 1e-3)
        argument_error(what + ".quaternion", "must be a unit quaternion (w, x, y, z)");
      t.linear() = quat.normalized().toRotationMatrix();
      return t;
    }
  }
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4)
    argument_error(what, "expected a 4x4 matrix or (position, quaternion (w, x, y, z))");
  auto r = a.unchecked<2>();
  Eigen::Matrix4d mat;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) mat(i, j) = r(i, j);
  if (!mat.allFinite()) argument_error(what, "numbers must be finite");
  const Eigen::Matrix3d rot = mat.topLeftCorner<3, 3>();
  if (!(rot.transpose() * rot).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || rot.determinant() < 0)
    argument_error(what, "the upper-left 3x3 block must be a rotation");
  t.matrix() = mat;
  return t;
}

std::pair<std::string, std::string> pddl_text(const std::string& text_or_path,
                                              const std::string& source) {
  const auto first = text_or_path.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && (text_or_path[first] == '(' || text_or_path[first] == ';'))
    return {text_or_path, source};
  return {planner::read_text_file(text_or_path), text_or_path};
}

}  // namespace pileplan::python

PYBIND11_MODULE(_pileplan, m) {
  using namespace pileplan::python;
  m.doc() = "pileplan's C++ library: support relations and safe bimanual planning for piles";
  init_errors(m);
  init_scene(m);
  init_support(m);
  init_planning(m);
  init_robot(m);
  init_perception(m);
  init_monitoring(m);
  init_simulation(m);
}
