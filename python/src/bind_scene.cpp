// Scenes and their objects: read-only views of the C++ scene model. Scenes are made from files,
// JSON text or dicts (Scene.from_dict in __init__.py goes through JSON, the one reader).

#include <sstream>

#include "bindings.h"
#include "pileplan/grounding/scene.h"

namespace pileplan::python {

using grounding::Object;
using grounding::Scene;

namespace {

py::array_t<double> vec3(const Eigen::Vector3d& v) {
  py::array_t<double> a(3);
  auto r = a.mutable_unchecked<1>();
  for (int i = 0; i < 3; ++i) r(i) = v[i];
  return a;
}

std::string object_repr(const Object& o) {
  std::ostringstream s;
  s << "Object(" << py::repr(py::str(o.id)).cast<std::string>() << ", " << to_string(o.shape);
  if (o.shape == grounding::ShapeType::kBox)
    s << ", extents=[" << o.extents.x() << ", " << o.extents.y() << ", " << o.extents.z() << "]";
  else
    s << ", radius=" << o.radius;
  if (o.shape == grounding::ShapeType::kCylinder) s << ", height=" << o.height;
  s << ", position=[" << o.position.x() << ", " << o.position.y() << ", " << o.position.z() << "]";
  if (o.is_static) s << ", static";
  s << ")";
  return s.str();
}

}  // namespace

void init_scene(py::module_& m) {
  py::class_<Object>(m, "Object", "One object of a scene: a box, cylinder or sphere with a pose.")
      .def_readonly("id", &Object::id)
      .def_property_readonly(
          "shape", [](const Object& o) { return std::string(to_string(o.shape)); },
          "\"box\", \"cylinder\" or \"sphere\"")
      .def_property_readonly(
          "extents", [](const Object& o) { return vec3(o.extents); },
          "box: full sizes along the local axes [m]")
      .def_readonly("radius", &Object::radius, "cylinder, sphere [m]")
      .def_readonly("height", &Object::height, "cylinder: full length along its local z [m]")
      .def_property_readonly("position", [](const Object& o) { return vec3(o.position); })
      .def_property_readonly(
          "orientation",
          [](const Object& o) {
            const auto& q = o.orientation;
            return py::make_tuple(q.w(), q.x(), q.y(), q.z());
          },
          "unit quaternion (w, x, y, z)")
      .def_property_readonly(
          "pose", [](const Object& o) { return to_numpy(o.pose()); },
          "4x4 homogeneous matrix in the world frame")
      .def_readonly("is_static", &Object::is_static, "a surface: never moved, never falls")
      .def_readonly("mass", &Object::mass, "[kg] when the scene gives it, else None")
      .def_readonly("density", &Object::density, "[kg/m^3] when the scene gives it, else None")
      .def_property_readonly("volume", &Object::volume, "[m^3]")
      .def("__repr__", &object_repr);

  py::class_<Scene>(m, "Scene", "A pile: objects in the world frame (z up, SI units).")
      .def_property_readonly(
          "objects", [](const Scene& s) { return s.objects; },
          "the objects in scene order (copies)")
      .def_readonly("description", &Scene::description)
      .def_property_readonly(
          "camera_pose",
          [](const Scene& s) -> py::object {
            if (!s.camera_pose) return py::none();
            Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
            t.translation() = s.camera_pose->position;
            t.linear() = s.camera_pose->orientation.toRotationMatrix();
            return to_numpy(t);
          },
          "where perception's camera was (4x4), or None")
      .def("find", &Scene::find, py::arg("id"), "index of the object with this id, or -1")
      .def(
          "__getitem__",
          [](const Scene& s, const std::string& id) {
            const int i = s.find(id);
            if (i < 0) throw py::key_error(id);
            return s.objects[static_cast<std::size_t>(i)];
          },
          py::arg("id"))
      .def("__contains__", [](const Scene& s, const std::string& id) { return s.find(id) >= 0; })
      .def("__len__", [](const Scene& s) { return s.objects.size(); })
      .def("to_json", &grounding::scene_to_json, "the scene file's text")
      .def_static("from_json", &grounding::parse_scene, py::arg("text"),
                  py::arg("source") = "<string>",
                  "parses a scene document; errors name `source` and the field")
      .def("__repr__", [](const Scene& s) {
        std::string ids;
        for (std::size_t i = 0; i < s.objects.size() && i < 6; ++i)
          ids += (i ? ", " : "") + s.objects[i].id;
        if (s.objects.size() > 6) ids += ", ...";
        return "<Scene " + std::to_string(s.objects.size()) + " objects: " + ids + ">";
      });

  m.def("load_scene", &grounding::load_scene, py::arg("path"),
        "Reads a scene file (JSON). Raises pileplan.Error naming the file and the field.");
}

}  // namespace pileplan::python
