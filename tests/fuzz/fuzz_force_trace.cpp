// Fuzz target: the force-trace CSV reader and the fall detector on what it reads.
#include <cstddef>
#include <cstdint>
#include <string>

#include "pileplan/error.h"
#include "pileplan/grounding/fall_detection.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pileplan::grounding;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto samples = parse_force_trace(text, "trace.csv");
    (void)detect_fall(samples);
  } catch (const pileplan::Error&) {
    // Rejected input.
  }
  return 0;
}
