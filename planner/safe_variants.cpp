#include "pileplan/planner/safe_variants.h"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "pileplan/error.h"

namespace pileplan::planner {

const SafeVariant* SafeExpansion::find(std::size_t op) const {
  auto it = std::lower_bound(variants.begin(), variants.end(), op,
                             [](const SafeVariant& v, std::size_t o) { return v.op < o; });
  return it != variants.end() && it->op == op ? &*it : nullptr;
}

namespace {

// "(supp a b)" -> {"supp", "a", "b"}: fact names are lower-case symbols separated by spaces.
std::vector<std::string> split_atom(const std::string& name) {
  std::vector<std::string> out;
  std::istringstream in(name.substr(1, name.size() >= 2 ? name.size() - 2 : 0));
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}

std::string atom_name(const std::string& pred, const std::vector<std::string>& args) {
  std::string s = "(" + pred;
  for (const auto& a : args) s += " " + a;
  return s + ")";
}

}  // namespace

namespace {

// Adds a plugin's required facts to an operator's precondition; false when one of them is not
// a fact of the task (it can never hold, so neither can the operator run).
bool add_requirements(Operator& op, const StepAlternative& a,
                      const std::map<std::string, FactId>& fact_id, const std::string& what,
                      std::vector<std::string>& conditions) {
  if (a.needs.empty()) return true;
  std::string need;
  for (const auto& f : a.needs) {
    auto it = fact_id.find(atom_name(f.predicate, f.args));
    if (it == fact_id.end()) return false;
    op.precondition.push_back({it->second, true});
    need += (need.empty() ? "" : " ") + atom_name(f.predicate, f.args);
  }
  conditions.push_back(what + " needs " + need + ": " + a.reason);
  return true;
}

// Every way the plugin can take a step: its answer's own, then its alternatives.
std::vector<StepAlternative> ways(const StepAnnotation& a) {
  std::vector<StepAlternative> w{{a.needs, a.details, a.reason}};
  w.insert(w.end(), a.alternatives.begin(), a.alternatives.end());
  return w;
}

std::map<std::string, FactId> fact_ids(const GroundTask& task) {
  std::map<std::string, FactId> ids;
  for (FactId f = 0; f < task.fact_names.size(); ++f) ids.emplace(task.fact_names[f], f);
  return ids;
}

}  // namespace

void check_plain_steps(GroundTask& task, const Domain& domain, const Problem& problem,
                       GroundingPlugin& plugin, SafeExpansion& out) {
  if (!domain.uncertainty) return;
  const auto& free_decl =
      domain.predicates[static_cast<std::size_t>(domain.uncertainty->free_hand_predicate)];
  std::set<std::string> hands;
  for (const auto& o : problem.objects)
    if (domain.is_subtype(o.type, free_decl.params[0].type)) hands.insert(o.name);
  const std::map<std::string, FactId> ids = fact_ids(task);
  std::vector<Operator> kept;
  kept.reserve(task.operators.size());
  for (Operator& op : task.operators) {
    auto hand = std::find_if(op.args.begin(), op.args.end(),
                             [&](const std::string& a) { return hands.count(a) > 0; });
    if (op.auxiliary || hand == op.args.end()) {
      kept.push_back(std::move(op));
      continue;
    }
    const StepQuery q{op.name, op.args, *hand};
    const StepAnnotation a = plugin.check_step(q);
    if (!a.applicable) {
      out.unreachable.emplace_back(q, a.reason);
      continue;
    }
    bool first = true;
    for (const StepAlternative& way : ways(a)) {
      Operator v = op;
      if (!add_requirements(v, way, ids, op.ipc_string(), out.conditions)) continue;
      if (!first) out.other_ways.push_back(kept.size());
      if (!way.details.empty()) out.step_details[kept.size()] = way.details;
      kept.push_back(std::move(v));
      first = false;
    }
    if (first) out.unreachable.emplace_back(q, a.reason + " (and what it needs can never hold)");
  }
  task.operators = std::move(kept);
}

SafeExpansion expand_safe_variants(GroundTask& task, const Domain& domain, const Problem& problem,
                                   const std::vector<FactId>& uncertain, GroundingPlugin& plugin,
                                   const std::vector<std::size_t>& other_ways) {
  SafeExpansion out;
  if (!domain.uncertainty || uncertain.empty()) return out;
  const UncertaintyDecl& u = *domain.uncertainty;
  const std::string& pred = domain.predicates[static_cast<std::size_t>(u.predicate)].name;
  const auto& free_decl = domain.predicates[static_cast<std::size_t>(u.free_hand_predicate)];
  const int supporter_arg = 1 - u.at_risk_arg;

  std::map<std::string, FactId> fact_id;
  for (FactId f = 0; f < task.fact_names.size(); ++f) fact_id.emplace(task.fact_names[f], f);
  auto fact = [&](const std::string& name) -> FactId {
    auto it = fact_id.find(name);
    if (it != fact_id.end()) return it->second;
    // A fact only a safe variant adds (the securing hand supports Y) is new to the task.
    const auto id = static_cast<FactId>(task.fact_names.size());
    task.fact_names.push_back(name);
    fact_id.emplace(name, id);
    return id;
  };

  // Hands: the objects the free-hand predicate can hold of, in problem order.
  std::vector<std::string> hands;
  for (const auto& o : problem.objects)
    if (domain.is_subtype(o.type, free_decl.params[0].type)) hands.push_back(o.name);
  const std::set<std::string> hand_set(hands.begin(), hands.end());

  // The uncertain atoms, split into supporter X and secured Y.
  std::map<FactId, std::pair<std::string, std::string>> atoms;
  for (FactId f : uncertain) {
    if (f >= task.fact_names.size()) throw Error("uncertain fact out of range");
    const auto parts = split_atom(task.fact_names[f]);
    if (parts.size() != 3 || parts[0] != pred)
      throw Error("uncertain fact " + task.fact_names[f] +
                  " is not of the declared uncertain predicate '" + pred + "'");
    atoms[f] = {parts[1 + static_cast<std::size_t>(supporter_arg)],
                parts[1 + static_cast<std::size_t>(u.at_risk_arg)]};
  }

  const std::size_t original_count = task.operators.size();
  for (std::size_t i = 0; i < original_count; ++i) {
    if (std::binary_search(other_ways.begin(), other_ways.end(), i)) continue;
    // A copy: adding variants reallocates task.operators.
    const Operator op = task.operators[i];
    for (const Literal& pre : op.precondition) {
      if (pre.value) continue;
      const auto atom = atoms.find(pre.fact);
      if (atom == atoms.end()) continue;
      std::string acting;
      for (const auto& a : op.args)
        if (hand_set.count(a)) {
          acting = a;
          break;
        }
      for (const std::string& h : hands) {
        if (h == acting || std::find(op.args.begin(), op.args.end(), h) != op.args.end()) continue;
        ++out.candidates;
        SafeStepQuery q{op.name, op.args, acting, h, atom->second.first, atom->second.second};
        const StepAnnotation a = plugin.check_safe_step(q);
        if (!a.applicable) {
          out.rejected.emplace_back(q, a.reason);
          continue;
        }
        std::vector<std::string> held(2);
        held[static_cast<std::size_t>(supporter_arg)] = h;
        held[static_cast<std::size_t>(u.at_risk_arg)] = q.secured;
        const FactId free_h = fact(atom_name(free_decl.name, {h}));
        const FactId hand_supports = fact(atom_name(pred, held));
        bool any = false;
        for (const StepAlternative& way : ways(a)) {
          Operator v = op;
          if (!add_requirements(v, way, fact_id,
                                "safe variant of " + op.ipc_string() + " with the " + h +
                                    " hand securing " + q.secured,
                                out.conditions))
            continue;
          std::replace(v.precondition.begin(), v.precondition.end(), pre, Literal{pre.fact, true});
          v.precondition.push_back({free_h, true});
          v.effects.push_back({{}, {hand_supports, true}});
          v.effects.push_back({{}, {free_h, false}});
          v.effects.push_back({{}, {pre.fact, false}});
          out.variants.push_back(
              {task.operators.size(), i, pre.fact, acting, h, q.supporter, q.secured, way.details});
          task.operators.push_back(std::move(v));
          any = true;
        }
        if (!any) out.rejected.emplace_back(q, a.reason + " (and what it needs can never hold)");
      }
    }
  }
  return out;
}

}  // namespace pileplan::planner
