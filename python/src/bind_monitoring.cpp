// Monitoring a safe step: fall detection from the securing hand's force trace, and the
// support graph corrected by what it showed (paper Algorithm 1).

#include <cmath>

#include "bindings.h"
#include "pileplan/grounding/fall_detection.h"
#include "pileplan/grounding/graph_correction.h"

namespace pileplan::python {

namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

struct PyVerdict {
  bool fell = false;
  std::optional<std::size_t> sample;
  std::optional<double> time;
  double max_filtered = 0;
  py::array_t<double> filtered;
};

// The vector moves into a capsule that the array keeps: no copy.
py::array_t<double> adopt(std::vector<double>&& v) {
  auto* owned = new std::vector<double>(std::move(v));
  py::capsule free_it(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>(static_cast<py::ssize_t>(owned->size()), owned->data(), free_it);
}

}  // namespace

void init_monitoring(py::module_& m) {
  py::class_<PyVerdict>(m, "FallVerdict", "Whether an object fell into the securing hand.")
      .def_readonly("fell", &PyVerdict::fell)
      .def_readonly("sample", &PyVerdict::sample, "first sample with f̂ > F_max, or None")
      .def_readonly("time", &PyVerdict::time, "its time [s], or None")
      .def_readonly("max_filtered", &PyVerdict::max_filtered, "max f̂ over the trace")
      .def_readonly("filtered", &PyVerdict::filtered, "f̂(k) for every sample (numpy)")
      .def("__bool__", [](const PyVerdict& v) { return v.fell; })
      .def("__repr__", [](const PyVerdict& v) {
        return std::string("FallVerdict(fell=") + (v.fell ? "True" : "False") +
               (v.time ? ", time=" + std::to_string(*v.time) : "") + ")";
      });

  m.def(
      "detect_fall",
      [](const py::handle& times, const py::handle& forces, int short_window, int long_window,
         double threshold) {
        DoubleArray t = DoubleArray::ensure(times), f = DoubleArray::ensure(forces);
        if (!t || t.ndim() != 1) argument_error("times", "expected a 1-D sequence of numbers");
        if (!f || f.ndim() != 1) argument_error("forces", "expected a 1-D sequence of numbers");
        if (t.size() != f.size())
          argument_error("forces", "has " + std::to_string(f.size()) + " samples, times has " +
                                       std::to_string(t.size()));
        grounding::FallDetectorParams p{short_window, long_window, threshold};
        p.validate();
        std::vector<grounding::ForceSample> s(static_cast<std::size_t>(t.size()));
        for (std::size_t i = 0; i < s.size(); ++i) {
          s[i] = {t.data()[i], f.data()[i]};
          if (!std::isfinite(s[i].time) || !std::isfinite(s[i].force))
            argument_error(
                (std::isfinite(s[i].time) ? "forces[" : "times[") + std::to_string(i) + "]",
                "must be finite");
          if (i > 0 && !(s[i].time > s[i - 1].time))
            argument_error("times[" + std::to_string(i) + "]", "times must increase");
        }
        grounding::FallVerdict v;
        {
          py::gil_scoped_release release;
          v = grounding::detect_fall(s, p);
        }
        return PyVerdict{v.fell, v.sample, v.time, v.max_filtered, adopt(std::move(v.filtered))};
      },
      py::arg("times"), py::arg("forces"),
      py::arg("short_window") = grounding::FallDetectorParams{}.short_window,
      py::arg("long_window") = grounding::FallDetectorParams{}.long_window,
      py::arg("threshold") = grounding::FallDetectorParams{}.threshold,
      "The median derivative filter f̂(k) = median(last v) − median(last w) over the force "
      "along gravity [N, positive pressing down]; a fall is f̂ above the threshold.");

  m.def(
      "_correct",
      [](const PySupportGraph& g, const std::string& target, const std::string& secured,
         const std::string& securing_hand, bool fell) {
        const auto c = grounding::correct_support_graph(
            g.graph, grounding::SafeStepRecord{target, secured, securing_hand}, fell);
        return py::make_tuple(PySupportGraph{c.resulting, std::nullopt, {}, {}, {}},
                              PySupportGraph{c.corrected_initial, std::nullopt, {}, {}, {}});
      },
      py::arg("graph"), py::arg("target"), py::arg("secured"), py::arg("securing_hand"),
      py::arg("fell"));
}

}  // namespace pileplan::python
