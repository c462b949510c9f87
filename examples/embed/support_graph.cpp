// Reads a scene through the pileplan grounding library and prints its support graph (α10N with
// uncertainty detection, the defaults), one edge a line.
//   support_graph SCENE.json
#include <iostream>

#include "pileplan/error.h"
#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/support_analysis.h"
#include "pileplan/grounding/support_graph_io.h"

int main(int argc, char** argv) {
  namespace pg = pileplan::grounding;
  if (argc != 2) {
    std::cerr << "usage: support_graph SCENE.json\n";
    return 2;
  }
  try {
    const pg::Scene scene = pg::load_scene(argv[1]);
    const pg::SupportResult result = pg::analyse_support(scene);
    std::cout << pg::support_graph_to_text(result.graph);
    return 0;
  } catch (const pileplan::Error& e) {
    std::cerr << e.what() << "\n";
    return 3;
  }
}
