// What makes a clearing task unsolvable whatever the search does, read off the support graph
// before planning, so that the user hears which objects and why at once instead of waiting for
// a search to exhaust its space or memory.
#pragma once

#include <string>
#include <vector>

#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/support_graph.h"

namespace pileplan::grounding {

struct SupportDeadlock {
  std::vector<std::string> objects;  // scene ids
  std::string reason;
};

// Movable objects of `scene` with no supporter in `graph` (lifting needs one), and cycles of
// certain support among movable objects (each would have to be lifted before the other; an
// uncertain edge in the cycle is fine: its safe variant secures the other object). Sorted by
// the first object's scene order.
std::vector<SupportDeadlock> find_support_deadlocks(const Scene& scene, const SupportGraph& graph);

// One line a deadlock for people: "cannot clear the pile: a, b: REASON\n" (empty for none).
std::string describe_deadlocks(const std::vector<SupportDeadlock>& deadlocks);

}  // namespace pileplan::grounding
