// Scoring a segmentation against a per-point ground-truth mask, and mOSD's label scheme. Plain
// counting: no PCL needed.
#include <map>
#include <string>

#include "pileplan/error.h"
#include "pileplan/grounding/segmentation.h"

namespace pileplan::grounding {

SegmentationScore score_segmentation(const std::vector<int>& truth,
                                     const std::vector<Segment>& segments, double threshold) {
  // Points per true object; std::map keeps the objects in ascending label order.
  std::map<int, std::size_t> object_points;
  for (int label : truth) {
    if (label >= 0) ++object_points[label];
  }

  // overlap[label][segment]: points of segment `segment` that belong to object `label`.
  std::map<int, std::map<std::size_t, std::size_t>> overlap;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    for (std::size_t i : segments[s].indices) {
      if (i >= truth.size()) {
        throw Error("score_segmentation: segment " + std::to_string(s) + " has point index " +
                    std::to_string(i) + " beyond the truth mask of " +
                    std::to_string(truth.size()) + " points");
      }
      if (truth[i] >= 0) ++overlap[truth[i]][s];
    }
  }

  SegmentationScore score;
  for (const auto& [label, points] : object_points) {
    ObjectSegmentationScore o;
    o.object = label;
    o.points = points;
    if (auto it = overlap.find(label); it != overlap.end()) {
      // Largest overlap; on a tie the lower segment index (ascending map order, strict >).
      for (const auto& [s, n] : it->second) {
        if (n > o.overlap) {
          o.overlap = n;
          o.segment = s;
        }
      }
    }
    if (o.overlap > 0) {
      o.coverage = static_cast<double>(o.overlap) / static_cast<double>(o.points);
      o.purity =
          static_cast<double>(o.overlap) / static_cast<double>(segments[o.segment].indices.size());
    }
    o.found = o.overlap > 0 && o.coverage >= threshold && o.purity >= threshold;
    if (o.found) ++score.found;
    score.objects.push_back(o);
  }
  return score;
}

int mosd_object_label(std::uint32_t label) {
  const std::uint32_t k = label / 10;
  return k >= 2 ? static_cast<int>(k) - 1 : -1;
}

}  // namespace pileplan::grounding
