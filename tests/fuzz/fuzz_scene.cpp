// Fuzz target: the scene JSON loader and the support analysis of what it loads.
#include <cstddef>
#include <cstdint>
#include <string>

#include "pileplan/error.h"
#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/support_analysis.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pileplan::grounding;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const Scene scene = parse_scene(text, "scene.json");
    // Bound the work per input: the analysis is quadratic in the object count at worst.
    if (scene.objects.size() > 50) return 0;
    (void)scene_to_json(scene);
    (void)analyse_support(scene);
  } catch (const pileplan::Error&) {
    // Rejected input.
  }
  return 0;
}
