// Fuzz target: the scene JSON loader and the support analysis of what it loads.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "pileplan/error.h"
#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/support_analysis.h"

namespace {

// Known finding 1 of docs/fuzzing.md: sizes or coordinates from about 1e155 on crash FCL inside
// analyse_support. Such scenes are only parsed until that is fixed, so that fuzzing goes on past
// it; tests/fuzz/findings/scene/ holds the inputs.
bool has_huge_number(const pileplan::grounding::Scene& scene) {
  auto huge = [](double v) { return std::abs(v) > 1e100; };
  for (const auto& o : scene.objects) {
    if (huge(o.radius) || huge(o.height)) return true;
    for (int i = 0; i < 3; ++i)
      if (huge(o.extents[i]) || huge(o.position[i])) return true;
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pileplan::grounding;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const Scene scene = parse_scene(text, "scene.json");
    // Bound the work per input: the analysis is quadratic in the object count at worst.
    if (scene.objects.size() > 50) return 0;
    (void)scene_to_json(scene);
    if (has_huge_number(scene)) return 0;
    (void)analyse_support(scene);
  } catch (const pileplan::Error&) {
    // Rejected input.
  }
  return 0;
}
