// Small helpers of the lifted AST: look-ups, file loading, printing for messages.
#include <fstream>
#include <sstream>

#include "pileplan/error.h"
#include "pileplan/planner/pddl.h"

namespace pileplan::planner {

namespace {

template <class Vec>
int find_by_name(const Vec& v, const std::string& name) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v[i].name == name) return static_cast<int>(i);
  return -1;
}

std::string term_string(const Domain& d, const Problem* p, const Term& t,
                        const std::vector<ObjectId>* binding) {
  if (t.kind == Term::Kind::Variable) {
    if (binding && t.index < static_cast<int>(binding->size()) && (*binding)[t.index] >= 0) {
      const ObjectId o = (*binding)[t.index];
      if (p) return p->objects[o].name;
      return d.constants[o].name;
    }
    return t.name;
  }
  return t.name;
}

// The name a quantified slot is written with, found where the body uses it.
const std::string* variable_name(const Condition& c, int slot) {
  for (const Term& t : c.atom.args)
    if (t.kind == Term::Kind::Variable && t.index == slot) return &t.name;
  for (const Condition& ch : c.children)
    if (const std::string* n = variable_name(ch, slot)) return n;
  return nullptr;
}

void condition_string(const Domain& d, const Problem* p, const Condition& c,
                      const std::vector<ObjectId>* binding, std::ostringstream& out) {
  auto children = [&](const char* word) {
    out << '(' << word;
    for (const Condition& ch : c.children) {
      out << ' ';
      condition_string(d, p, ch, binding, out);
    }
    out << ')';
  };
  auto variables = [&]() {
    out << '(';
    for (std::size_t i = 0; i < c.variables.size(); ++i) {
      if (i) out << ' ';
      const std::string* name = variable_name(c.children[0], c.variables[i]);
      if (name)
        out << *name;
      else
        out << "?v" << c.variables[i];
    }
    out << ')';
  };
  switch (c.kind) {
    case Condition::Kind::True:
      out << "(and)";
      break;
    case Condition::Kind::Atom:
      out << to_string(d, p, c.atom, binding);
      break;
    case Condition::Kind::Equals:
      out << "(= " << term_string(d, p, c.atom.args[0], binding) << ' '
          << term_string(d, p, c.atom.args[1], binding) << ')';
      break;
    case Condition::Kind::Not:
      children("not");
      break;
    case Condition::Kind::And:
      children("and");
      break;
    case Condition::Kind::Or:
      children("or");
      break;
    case Condition::Kind::Imply:
      children("imply");
      break;
    case Condition::Kind::Exists:
    case Condition::Kind::Forall:
      out << '(' << (c.kind == Condition::Kind::Exists ? "exists " : "forall ");
      variables();
      out << ' ';
      condition_string(d, p, c.children[0], binding, out);
      out << ')';
      break;
  }
}

}  // namespace

int Domain::find_type(const std::string& n) const {
  return find_by_name(types, n);
}
int Domain::find_predicate(const std::string& n) const {
  return find_by_name(predicates, n);
}
int Domain::find_function(const std::string& n) const {
  return find_by_name(functions, n);
}
int Domain::find_action(const std::string& n) const {
  return find_by_name(actions, n);
}
int Problem::find_object(const std::string& n) const {
  return find_by_name(objects, n);
}

bool Domain::is_subtype(TypeId t, TypeId ancestor) const {
  // The parser rejects cycles, so the walk ends at "object" (parent -1).
  for (; t >= 0; t = types[t].parent)
    if (t == ancestor) return true;
  return false;
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(SourceLocation{path, 0, 0, ""}, "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw Error(SourceLocation{path, 0, 0, ""}, "cannot read file");
  return ss.str();
}

Domain load_domain(const std::string& path) {
  return parse_domain(read_text_file(path), path);
}

Problem load_problem(const std::string& path, const Domain& domain) {
  return parse_problem(read_text_file(path), path, domain);
}

std::string to_string(const Domain& d, const Problem* p, const Atom& a,
                      const std::vector<ObjectId>* binding) {
  std::string s = "(" + d.predicates[a.predicate].name;
  for (const Term& t : a.args) s += " " + term_string(d, p, t, binding);
  return s + ")";
}

std::string to_string(const Domain& d, const Problem* p, const Condition& c,
                      const std::vector<ObjectId>* binding) {
  std::ostringstream out;
  condition_string(d, p, c, binding, out);
  return out.str();
}

}  // namespace pileplan::planner
