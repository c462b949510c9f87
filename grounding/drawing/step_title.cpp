// One wording for every storyboard's step titles.
#include "pileplan/grounding/scene_drawing.h"

namespace pileplan::grounding {

std::string step_title(const StepSummary& s) {
  std::string t = "step " + std::to_string(s.step) + ": " + s.action;
  if (!s.object.empty()) t += " " + s.object;
  if (s.acting) t += std::string(" (") + to_string(*s.acting) + ")";
  if (s.securing) {
    t += std::string(", ") + to_string(*s.securing) + " secures";
    if (!s.secured.empty()) t += " " + s.secured;
  }
  if (!s.fallen.empty()) {
    t += " \u2014 ";
    for (std::size_t i = 0; i < s.fallen.size(); ++i) t += (i ? ", " : "") + s.fallen[i];
    t += " fell";
  }
  if (!s.note.empty()) t += " \u2014 " + s.note;
  return t;
}

}  // namespace pileplan::grounding
