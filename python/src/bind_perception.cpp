// Perception: a cloud (file, or numpy N×3 / H×W×3 with NaN for invalid pixels) to a scene.

#include <cmath>

#include "bindings.h"
#include "pileplan/grounding/perception.h"
#include "pileplan/grounding/point_cloud.h"

namespace pileplan::python {

namespace {

using grounding::PointCloud;

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;
using ByteArray = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>;

// Organised (H×W×3) clouds keep every pixel; unorganised (N×3) ones drop non-finite points, as
// the PCD reader does.
PointCloud cloud_from_numpy(const py::handle& points, const py::handle& colours) {
  FloatArray a = FloatArray::ensure(points);
  if (!a) argument_error("cloud", "expected a path or a numpy array N×3 or H×W×3");
  const bool organised = a.ndim() == 3;
  if (!((a.ndim() == 2 || organised) && a.shape(a.ndim() - 1) == 3))
    argument_error("cloud", "expected shape N×3 or H×W×3");
  ByteArray c;
  if (!colours.is_none()) {
    c = ByteArray::ensure(colours);
    if (!c || c.ndim() != a.ndim() || c.size() != a.size())
      argument_error("colours", "expected uint8 colours of the cloud's shape");
  }
  PointCloud cloud;
  const std::size_t n = static_cast<std::size_t>(a.size() / 3);
  cloud.width = organised ? static_cast<int>(a.shape(1)) : 0;
  cloud.height = organised ? static_cast<int>(a.shape(0)) : 1;
  const float* p = a.data();
  const std::uint8_t* col = c ? c.data() : nullptr;
  cloud.points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f v(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
    if (!organised && !v.allFinite()) continue;
    cloud.points.push_back(v);
    if (col) cloud.colours.push_back({col[3 * i], col[3 * i + 1], col[3 * i + 2]});
  }
  if (!organised) cloud.width = static_cast<int>(cloud.points.size());
  if (cloud.finite_count() == 0) argument_error("cloud", "has no finite point");
  return cloud;
}

// What perception saw besides the scene, for debugging and pictures.
struct PyPerception {
  grounding::PerceptionResult r;
};

py::array_t<std::int64_t> indices(const std::vector<std::size_t>& v) {
  py::array_t<std::int64_t> a(static_cast<py::ssize_t>(v.size()));
  auto* d = a.mutable_data();
  for (std::size_t i = 0; i < v.size(); ++i) d[i] = static_cast<std::int64_t>(v[i]);
  return a;
}

// The cloud moves into a capsule that the arrays keep: no copy of the points.
py::tuple cloud_to_numpy(PointCloud&& c) {
  auto* owned = new PointCloud(std::move(c));
  py::capsule keep(owned, [](void* p) { delete static_cast<PointCloud*>(p); });
  const auto n = static_cast<py::ssize_t>(owned->points.size());
  std::vector<py::ssize_t> shape{n, 3}, strides{static_cast<py::ssize_t>(sizeof(Eigen::Vector3f)),
                                                static_cast<py::ssize_t>(sizeof(float))};
  if (owned->organised()) {
    shape = {owned->height, owned->width, 3};
    strides = {static_cast<py::ssize_t>(owned->width * sizeof(Eigen::Vector3f)),
               static_cast<py::ssize_t>(sizeof(Eigen::Vector3f)),
               static_cast<py::ssize_t>(sizeof(float))};
  }
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float));
  py::array_t<float> points(shape, strides, owned->points[0].data(), keep);
  py::object colours = py::none();
  if (owned->has_colours()) {
    auto cs = shape;
    std::vector<py::ssize_t> cstr(strides.size());
    for (std::size_t i = 0; i < strides.size(); ++i) cstr[i] = strides[i] / 4;
    colours = py::array_t<std::uint8_t>(cs, cstr, owned->colours[0].data(), keep);
  }
  return py::make_tuple(points, colours);
}

}  // namespace

void init_perception(py::module_& m) {
  m.def(
      "load_cloud",
      [](const std::string& path) {
        PointCloud c;
        {
          py::gil_scoped_release release;
          c = grounding::load_point_cloud(path);
        }
        return cloud_to_numpy(std::move(c));
      },
      py::arg("path"),
      "Reads a PCD or PLY cloud: (points, colours), points H×W×3 float32 for an organised "
      "cloud (NaN where a pixel has no depth) or N×3, colours uint8 of the same shape or None; "
      "both views of one buffer, no copy.");

  py::class_<PyPerception>(m, "Perception", "Perception's intermediate results.")
      .def_property_readonly("scene", [](const PyPerception& p) { return p.r.scene; })
      .def_property_readonly(
          "table_plane",
          [](const PyPerception& p) {
            const auto& c = p.r.table.coefficients;
            return py::make_tuple(c[0], c[1], c[2], c[3]);
          },
          "(a, b, c, d) of n·p + d = 0 in the cloud's frame")
      .def_property_readonly("table_inliers",
                             [](const PyPerception& p) { return indices(p.r.table.inliers); })
      .def_property_readonly(
          "segments",
          [](const PyPerception& p) {
            py::list out;
            for (const auto& s : p.r.segments) {
              py::dict d;
              d["id"] = s.fitted ? s.shape.object.id : std::string();
              d["fitted"] = s.fitted;
              d["reason"] = s.reason;
              d["inlier_ratio"] = s.shape.inlier_ratio;
              d["indices"] = indices(s.segment.indices);
              out.append(d);
            }
            return out;
          },
          "per segment: id, fitted, reason, inlier_ratio, indices (into points)")
      .def_property_readonly(
          "points",
          [](py::object self) {
            // A view of the C++ cloud, no copy: it lives as long as this object.
            const auto& p = self.cast<const PyPerception&>();
            const auto n = static_cast<py::ssize_t>(p.r.cloud.points.size());
            return py::array_t<float>(
                {n, py::ssize_t{3}},
                {static_cast<py::ssize_t>(sizeof(Eigen::Vector3f)),
                 static_cast<py::ssize_t>(sizeof(float))},
                p.r.cloud.points.empty() ? nullptr : p.r.cloud.points[0].data(), self);
          },
          "the input cloud's points in the scene's world frame (N×3 float32, a view)")
      .def_property_readonly("times", [](const PyPerception& p) {
        py::dict d;
        for (const auto& t : p.r.times) d[py::str(t.stage)] = t.seconds;
        return d;
      });

  m.def(
      "_perceive",
      [](const py::object& cloud, const py::object& colours, bool debug) -> py::object {
        PointCloud c;
        if (py::isinstance<py::str>(cloud)) {
          if (!colours.is_none()) argument_error("colours", "only with a numpy cloud");
          const std::string path = cloud.cast<std::string>();
          py::gil_scoped_release release;
          c = grounding::load_point_cloud(path);
        } else {
          c = cloud_from_numpy(cloud, colours);
        }
        PyPerception p;
        {
          py::gil_scoped_release release;
          p.r = grounding::perceive(c);
        }
        if (!debug) return py::cast(p.r.scene);
        return py::cast(std::move(p));
      },
      py::arg("cloud"), py::arg("colours"), py::arg("debug"));
}

}  // namespace pileplan::python
