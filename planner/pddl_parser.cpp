// PDDL domain and problem parser: S-expressions → the resolved lifted AST of pddl.h.
// Every name is resolved here, so that an undeclared predicate, type, object or variable is
// reported with its position and never reaches the instantiator.
#include <algorithm>
#include <cctype>
#include <cstdint>
#include <map>
#include <set>
#include <utility>

#include "pileplan/error.h"
#include "pileplan/planner/pddl.h"
#include "sexpr.h"

namespace pileplan::planner {

namespace {

using detail::SExpr;

const std::set<std::string>& supported_requirements() {
  static const std::set<std::string> kSupported = {":strips",
                                                   ":typing",
                                                   ":negative-preconditions",
                                                   ":equality",
                                                   ":disjunctive-preconditions",
                                                   ":existential-preconditions",
                                                   ":universal-preconditions",
                                                   ":quantified-preconditions",
                                                   ":conditional-effects",
                                                   ":adl",
                                                   ":action-costs"};
  return kSupported;
}

bool is_variable_name(const std::string& s) {
  return !s.empty() && s[0] == '?';
}

// Parses a non-negative integer, optionally written with a zero fraction ("5", "5.0").
bool parse_nonnegative_integer(const std::string& s, std::int64_t* out, bool* negative) {
  *negative = false;
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '-' || s[i] == '+')) {
    *negative = s[i] == '-';
    ++i;
  }
  std::int64_t v = 0;
  std::size_t digits = 0;
  for (; i < s.size() && s[i] >= '0' && s[i] <= '9'; ++i, ++digits) {
    if (v > (INT64_MAX - 9) / 10) return false;
    v = v * 10 + (s[i] - '0');
  }
  if (digits == 0) return false;
  if (i < s.size() && s[i] == '.') {
    ++i;
    for (; i < s.size(); ++i)
      if (s[i] != '0') return false;
  }
  if (i != s.size()) return false;
  *out = v;
  return true;
}

bool looks_numeric(const std::string& s) {
  return !s.empty() && (std::isdigit(static_cast<unsigned char>(s[0])) ||
                        ((s[0] == '-' || s[0] == '+' || s[0] == '.') && s.size() > 1));
}

// Shared by the domain and the problem parser: diagnostics, typed lists, conditions.
class ParserBase {
 public:
  explicit ParserBase(std::string file) : file_(std::move(file)) {}
  virtual ~ParserBase() = default;

 protected:
  [[noreturn]] void fail(TextPos at, const std::string& msg) const {
    throw Error(SourceLocation{file_, at.line, at.column, ""}, msg);
  }

  const SExpr& expect_list(const SExpr& e, const std::string& what) const {
    if (!e.is_list) fail(e.pos, "expected " + what + ", found '" + e.symbol + "'");
    return e;
  }
  const std::string& expect_symbol(const SExpr& e, const std::string& what) const {
    if (e.is_list) fail(e.pos, "expected " + what + ", found a list");
    return e.symbol;
  }
  // The head symbol of a non-empty list, or "" for an empty list or a list headed by a list.
  static const std::string& head(const SExpr& e) {
    static const std::string kEmpty;
    if (!e.is_list || e.items.empty() || e.items[0].is_list) return kEmpty;
    return e.items[0].symbol;
  }
  void expect_size(const SExpr& e, std::size_t n, const std::string& what) const {
    if (e.items.size() != n)
      fail(e.pos, what + " expects " + std::to_string(n - 1) + " argument" + (n == 2 ? "" : "s") +
                      ", got " + std::to_string(e.items.size() - 1));
  }

  // Resolves a type name written at `pos`; `either` and undeclared names are errors.
  TypeId resolve_type(const Domain& d, const SExpr& t) const {
    if (t.is_list) {
      if (head(t) == "either") fail(t.pos, "'either' types are not supported");
      fail(t.pos, "expected a type name, found a list");
    }
    const int id = d.find_type(t.symbol);
    if (id < 0) fail(t.pos, "undeclared type '" + t.symbol + "'");
    return id;
  }

  // "a b - t c ?x - u": names with types; names without a trailing "- type" are objects.
  // `variables` selects whether the names must start with '?' or must not.
  std::vector<TypedName> parse_typed_list(const Domain& d, const std::vector<SExpr>& items,
                                          std::size_t from, bool variables,
                                          const std::string& what) const {
    std::vector<TypedName> out;
    std::size_t pending = 0;  // names since the last "- type"
    for (std::size_t i = from; i < items.size(); ++i) {
      const SExpr& e = items[i];
      if (!e.is_list && e.symbol == "-") {
        if (pending == 0) fail(e.pos, "'-' without a name before it");
        if (i + 1 >= items.size()) fail(e.pos, "'-' without a type after it");
        const TypeId t = resolve_type(d, items[i + 1]);
        for (std::size_t k = out.size() - pending; k < out.size(); ++k) out[k].type = t;
        pending = 0;
        ++i;
        continue;
      }
      const std::string& name = expect_symbol(e, what);
      if (variables && !is_variable_name(name))
        fail(e.pos, "expected a variable (?name), found '" + name + "'");
      if (!variables && is_variable_name(name))
        fail(e.pos, "expected " + what + ", found variable '" + name + "'");
      out.push_back(TypedName{name, 0, e.pos});
      ++pending;
    }
    return out;
  }

  void check_requirements(const SExpr& sec, std::vector<std::string>* reqs,
                          bool* action_costs) const {
    for (std::size_t i = 1; i < sec.items.size(); ++i) {
      const std::string& r = expect_symbol(sec.items[i], "a requirement");
      if (!supported_requirements().count(r))
        fail(sec.items[i].pos, "unsupported requirement '" + r + "'");
      if (r == ":action-costs") *action_costs = true;
      reqs->push_back(r);
    }
  }

  // --- conditions --------------------------------------------------------------------------

  // Variable scopes of one action or goal: innermost binding of a name wins.
  struct Scope {
    std::vector<TypedName>* slots = nullptr;
    std::vector<std::pair<std::string, int>> visible;  // name → slot, innermost last

    int lookup(const std::string& name) const {
      for (auto it = visible.rbegin(); it != visible.rend(); ++it)
        if (it->first == name) return it->second;
      return -1;
    }
    int declare(const TypedName& v) {
      const int slot = static_cast<int>(slots->size());
      slots->push_back(v);
      visible.emplace_back(v.name, slot);
      return slot;
    }
  };

  // Looks up a non-variable name: a constant (domain) or an object (problem); -1 if unknown.
  virtual int lookup_object(const std::string& name) const = 0;
  virtual const Domain& domain() const = 0;

  Term parse_term(const SExpr& e, const Scope& scope) const {
    const std::string& s = expect_symbol(e, "a variable or an object");
    Term t;
    t.name = s;
    if (is_variable_name(s)) {
      const int slot = scope.lookup(s);
      if (slot < 0) fail(e.pos, "undeclared variable '" + s + "'");
      t.kind = Term::Kind::Variable;
      t.index = slot;
    } else {
      const int obj = lookup_object(s);
      if (obj < 0) fail(e.pos, "undeclared " + object_word() + " '" + s + "'");
      t.kind = Term::Kind::Object;
      t.index = obj;
    }
    return t;
  }
  virtual std::string object_word() const = 0;

  Atom parse_atom(const SExpr& e, const Scope& scope) const {
    const Domain& d = domain();
    if (e.items.empty()) fail(e.pos, "expected an atom, found ()");
    const std::string& name = expect_symbol(e.items[0], "a predicate name");
    const int p = d.find_predicate(name);
    if (p < 0) fail(e.items[0].pos, "unknown predicate '" + name + "'");
    const std::size_t arity = d.predicates[p].params.size();
    if (e.items.size() - 1 != arity)
      fail(e.pos, "predicate '" + name + "' takes " + std::to_string(arity) + " argument" +
                      (arity == 1 ? "" : "s") + ", got " + std::to_string(e.items.size() - 1));
    Atom a;
    a.predicate = p;
    a.pos = e.pos;
    for (std::size_t i = 1; i < e.items.size(); ++i)
      a.args.push_back(parse_term(e.items[i], scope));
    return a;
  }

  std::vector<int> parse_quantified_variables(const SExpr& vars, Scope* scope) const {
    expect_list(vars, "a variable list");
    const std::vector<TypedName> typed =
        parse_typed_list(domain(), vars.items, 0, true, "a variable");
    std::vector<int> slots;
    for (const TypedName& v : typed) slots.push_back(scope->declare(v));
    return slots;
  }

  Condition parse_condition(const SExpr& e, Scope* scope) const {
    Condition c;
    c.pos = e.pos;
    if (!e.is_list) fail(e.pos, "expected a condition in parentheses, found '" + e.symbol + "'");
    if (e.items.empty()) return c;  // () is the empty conjunction
    if (e.items[0].is_list) fail(e.items[0].pos, "expected a predicate or a connective");
    const std::string& h = e.items[0].symbol;
    if (h == "and" || h == "or") {
      c.kind = h == "and" ? Condition::Kind::And : Condition::Kind::Or;
      for (std::size_t i = 1; i < e.items.size(); ++i)
        c.children.push_back(parse_condition(e.items[i], scope));
    } else if (h == "not") {
      expect_size(e, 2, "'not'");
      c.kind = Condition::Kind::Not;
      c.children.push_back(parse_condition(e.items[1], scope));
    } else if (h == "imply") {
      expect_size(e, 3, "'imply'");
      c.kind = Condition::Kind::Imply;
      c.children.push_back(parse_condition(e.items[1], scope));
      c.children.push_back(parse_condition(e.items[2], scope));
    } else if (h == "exists" || h == "forall") {
      expect_size(e, 3, "'" + h + "'");
      c.kind = h == "exists" ? Condition::Kind::Exists : Condition::Kind::Forall;
      const std::size_t mark = scope->visible.size();
      c.variables = parse_quantified_variables(e.items[1], scope);
      c.children.push_back(parse_condition(e.items[2], scope));
      scope->visible.resize(mark);
    } else if (h == "=") {
      expect_size(e, 3, "'='");
      c.kind = Condition::Kind::Equals;
      c.atom.pos = e.pos;
      c.atom.args.push_back(parse_term(e.items[1], *scope));
      c.atom.args.push_back(parse_term(e.items[2], *scope));
    } else if (h == "when" || h == "increase" || h == "decrease" || h == "assign" || h == "<" ||
               h == ">" || h == "<=" || h == ">=") {
      fail(e.items[0].pos, "'" + h + "' is not allowed in a condition");
    } else {
      c.kind = Condition::Kind::Atom;
      c.atom = parse_atom(e, *scope);
    }
    return c;
  }

  std::string file_;
};

// --- domain ----------------------------------------------------------------------------------

class DomainParser : public ParserBase {
 public:
  explicit DomainParser(const std::string& file) : ParserBase(file) {
    d_.file = file;
    d_.types.push_back(TypeDecl{"object", -1});
  }

  Domain parse(const std::string& text) {
    TextPos eof;
    std::vector<SExpr> top = detail::read_sexprs(text, file_, &eof);
    if (top.empty()) fail(TextPos{1, 1}, "empty file: expected '(define (domain NAME) ...)'");
    if (top.size() > 1) fail(top[1].pos, "unexpected text after the domain definition");
    const SExpr& def = top[0];
    if (head(def) != "define") fail(def.pos, "expected '(define (domain NAME) ...)'");
    if (def.items.size() < 2 || head(def.items[1]) != "domain")
      fail(def.items.size() < 2 ? def.end : def.items[1].pos, "expected '(domain NAME)'");
    const SExpr& dn = def.items[1];
    if (dn.items.size() != 2) fail(dn.pos, "expected '(domain NAME)'");
    d_.name = expect_symbol(dn.items[1], "the domain name");

    // One entry per section keyword; a new section is one more line here.
    using Handler = void (DomainParser::*)(const SExpr&);
    static const std::map<std::string, Handler> kSections = {
        {":requirements", &DomainParser::parse_requirements},
        {":types", &DomainParser::parse_types},
        {":constants", &DomainParser::parse_constants},
        {":predicates", &DomainParser::parse_predicates},
        {":functions", &DomainParser::parse_functions},
        {":action", &DomainParser::parse_action},
        {":uncertain", &DomainParser::parse_uncertain},
    };
    std::set<std::string> seen;
    for (std::size_t i = 2; i < def.items.size(); ++i) {
      const SExpr& sec = def.items[i];
      expect_list(sec, "a section such as '(:predicates ...)'");
      if (sec.items.empty() || sec.items[0].is_list)
        fail(sec.pos, "expected a section keyword such as ':predicates'");
      const std::string& key = sec.items[0].symbol;
      auto it = kSections.find(key);
      if (it == kSections.end())
        fail(sec.items[0].pos, "unknown or unsupported domain section '" + key + "'");
      if (key != ":action" && !seen.insert(key).second)
        fail(sec.items[0].pos, "duplicate section '" + key + "'");
      (this->*(it->second))(sec);
    }
    return std::move(d_);
  }

 private:
  int lookup_object(const std::string& name) const override {
    auto it = constant_index_.find(name);
    return it == constant_index_.end() ? -1 : it->second;
  }
  const Domain& domain() const override { return d_; }
  std::string object_word() const override { return "constant"; }

  void parse_requirements(const SExpr& sec) {
    check_requirements(sec, &d_.requirements, &d_.has_action_costs);
  }

  void parse_types(const SExpr& sec) {
    // Names first (a parent may be written after its children), then parents, then cycles.
    struct Decl {
      std::string name;
      TextPos pos;
      std::string parent;
      TextPos parent_pos;
    };
    std::vector<Decl> decls;
    std::size_t pending = 0;
    for (std::size_t i = 1; i < sec.items.size(); ++i) {
      const SExpr& e = sec.items[i];
      if (!e.is_list && e.symbol == "-") {
        if (pending == 0) fail(e.pos, "'-' without a type name before it");
        if (i + 1 >= sec.items.size()) fail(e.pos, "'-' without a parent type after it");
        const SExpr& p = sec.items[i + 1];
        if (p.is_list) {
          if (head(p) == "either") fail(p.pos, "'either' types are not supported");
          fail(p.pos, "expected a parent type name, found a list");
        }
        for (std::size_t k = decls.size() - pending; k < decls.size(); ++k) {
          decls[k].parent = p.symbol;
          decls[k].parent_pos = p.pos;
        }
        pending = 0;
        ++i;
        continue;
      }
      const std::string& name = expect_symbol(e, "a type name");
      if (is_variable_name(name)) fail(e.pos, "expected a type name, found '" + name + "'");
      decls.push_back(Decl{name, e.pos, "", {}});
      ++pending;
    }
    auto intern = [&](const std::string& name) {
      int id = d_.find_type(name);
      if (id < 0) {
        id = static_cast<int>(d_.types.size());
        d_.types.push_back(TypeDecl{name, 0});
      }
      return id;
    };
    for (const Decl& dl : decls) intern(dl.name);
    for (const Decl& dl : decls)
      if (!dl.parent.empty()) intern(dl.parent);
    std::vector<bool> has_parent(d_.types.size(), false);
    for (const Decl& dl : decls) {
      const int id = d_.find_type(dl.name);
      if (dl.parent.empty()) continue;
      if (id == 0) {
        if (dl.parent == "object") continue;
        fail(dl.pos, "type 'object' cannot have a parent type");
      }
      const int parent = d_.find_type(dl.parent);
      if (has_parent[id] && d_.types[id].parent != parent)
        fail(dl.pos, "type '" + dl.name + "' declared with two different parent types");
      d_.types[id].parent = parent;
      has_parent[id] = true;
    }
    for (const Decl& dl : decls) {
      int t = d_.find_type(dl.name);
      for (std::size_t steps = 0; t > 0; ++steps) {
        if (steps > d_.types.size())
          fail(dl.pos, "cycle in the type hierarchy involving type '" + dl.name + "'");
        t = d_.types[t].parent;
      }
    }
  }

  void parse_constants(const SExpr& sec) {
    for (TypedName& c : parse_typed_list(d_, sec.items, 1, false, "a constant name")) {
      auto it = constant_index_.find(c.name);
      if (it != constant_index_.end()) {
        if (d_.constants[it->second].type != c.type)
          fail(c.pos, "constant '" + c.name + "' declared twice with different types");
        continue;
      }
      constant_index_.emplace(c.name, static_cast<int>(d_.constants.size()));
      d_.constants.push_back(std::move(c));
    }
  }

  void parse_predicates(const SExpr& sec) {
    for (std::size_t i = 1; i < sec.items.size(); ++i) {
      const SExpr& e = expect_list(sec.items[i], "a predicate declaration '(name ?x ...)'");
      if (e.items.empty()) fail(e.pos, "empty predicate declaration");
      const std::string& name = expect_symbol(e.items[0], "a predicate name");
      if (name == "=" || is_variable_name(name))
        fail(e.items[0].pos, "invalid predicate name '" + name + "'");
      if (d_.find_predicate(name) >= 0)
        fail(e.items[0].pos, "predicate '" + name + "' declared twice");
      d_.predicates.push_back(
          PredicateDecl{name, parse_typed_list(d_, e.items, 1, true, "a parameter")});
    }
  }

  // (:uncertain (PRED ?a ?b ...) :at-risk ?b :free-hand FREE), after :predicates.
  void parse_uncertain(const SExpr& sec) {
    UncertaintyDecl u;
    u.pos = sec.pos;
    if (sec.items.size() != 6)
      fail(sec.pos, "expected (:uncertain (PREDICATE ?x ...) :at-risk ?x :free-hand PREDICATE)");
    const SExpr& atom = expect_list(sec.items[1], "the uncertain atom '(PREDICATE ?x ...)'");
    if (atom.items.empty()) fail(atom.pos, "empty atom");
    const std::string& pname = expect_symbol(atom.items[0], "a predicate name");
    u.predicate = d_.find_predicate(pname);
    if (u.predicate < 0)
      fail(atom.items[0].pos, "unknown predicate '" + pname + "' (declare :predicates first)");
    const auto& params = d_.predicates[static_cast<std::size_t>(u.predicate)].params;
    if (params.size() != 2)
      fail(atom.items[0].pos, "the uncertain predicate '" + pname +
                                  "' must take two arguments (supporter and supported)");
    if (atom.items.size() != params.size() + 1)
      fail(atom.pos,
           "predicate '" + pname + "' takes " + std::to_string(params.size()) + " arguments");
    std::vector<std::string> vars;
    for (std::size_t i = 1; i < atom.items.size(); ++i) {
      const std::string& v = expect_symbol(atom.items[i], "a variable");
      if (!is_variable_name(v)) fail(atom.items[i].pos, "expected a variable, found '" + v + "'");
      vars.push_back(v);
    }
    for (std::size_t k = 2; k < 6; k += 2) {
      const std::string& key = expect_symbol(sec.items[k], "':at-risk' or ':free-hand'");
      const SExpr& val = sec.items[k + 1];
      if (key == ":at-risk") {
        const std::string& v = expect_symbol(val, "a variable of the atom");
        const auto it = std::find(vars.begin(), vars.end(), v);
        if (it == vars.end()) fail(val.pos, "'" + v + "' is not a variable of the atom");
        u.at_risk_arg = static_cast<int>(it - vars.begin());
      } else if (key == ":free-hand") {
        const std::string& f = expect_symbol(val, "a predicate name");
        u.free_hand_predicate = d_.find_predicate(f);
        if (u.free_hand_predicate < 0) fail(val.pos, "unknown predicate '" + f + "'");
        if (d_.predicates[static_cast<std::size_t>(u.free_hand_predicate)].params.size() != 1)
          fail(val.pos, "the free-hand predicate '" + f + "' must take one argument (the hand)");
      } else {
        fail(sec.items[k].pos, "expected ':at-risk' or ':free-hand', found '" + key + "'");
      }
    }
    if (u.at_risk_arg < 0) fail(sec.pos, "missing ':at-risk ?VARIABLE'");
    if (u.free_hand_predicate < 0) fail(sec.pos, "missing ':free-hand PREDICATE'");
    d_.uncertainty = u;
  }

  void parse_functions(const SExpr& sec) {
    for (std::size_t i = 1; i < sec.items.size(); ++i) {
      const SExpr& e = sec.items[i];
      if (!e.is_list && e.symbol == "-") {
        if (i + 1 >= sec.items.size() || sec.items[i + 1].is_list ||
            sec.items[i + 1].symbol != "number")
          fail(e.pos, "only numeric functions ('- number') are supported");
        ++i;
        continue;
      }
      expect_list(e, "a function declaration '(name ?x ...)'");
      if (e.items.empty()) fail(e.pos, "empty function declaration");
      const std::string& name = expect_symbol(e.items[0], "a function name");
      if (d_.find_function(name) >= 0)
        fail(e.items[0].pos, "function '" + name + "' declared twice");
      FunctionDecl f{name, parse_typed_list(d_, e.items, 1, true, "a parameter")};
      if (name == "total-cost") {
        if (!f.params.empty()) fail(e.pos, "'total-cost' takes no arguments");
        d_.has_action_costs = true;
      }
      d_.functions.push_back(std::move(f));
    }
  }

  void parse_action(const SExpr& sec) {
    if (sec.items.size() < 2) fail(sec.pos, "expected an action name after ':action'");
    Action a;
    a.name = expect_symbol(sec.items[1], "an action name");
    a.pos = sec.items[1].pos;
    if (d_.find_action(a.name) >= 0) fail(a.pos, "action '" + a.name + "' declared twice");
    Scope scope;
    scope.slots = &a.variables;
    const SExpr* pre = nullptr;
    const SExpr* eff = nullptr;
    std::set<std::string> seen;
    for (std::size_t i = 2; i < sec.items.size(); i += 2) {
      const std::string& key =
          expect_symbol(sec.items[i], "':parameters', ':precondition' or ':effect'");
      if (key != ":parameters" && key != ":precondition" && key != ":effect")
        fail(sec.items[i].pos, "unknown action field '" + key + "'");
      if (!seen.insert(key).second) fail(sec.items[i].pos, "duplicate field '" + key + "'");
      if (i + 1 >= sec.items.size()) fail(sec.items[i].pos, "'" + key + "' without a value");
      const SExpr& val = sec.items[i + 1];
      if (key == ":parameters") {
        if (pre || eff) fail(sec.items[i].pos, "':parameters' must come first");
        expect_list(val, "a parameter list");
        for (const TypedName& v : parse_typed_list(d_, val.items, 0, true, "a parameter")) {
          if (scope.lookup(v.name) >= 0) fail(v.pos, "parameter '" + v.name + "' declared twice");
          scope.declare(v);
        }
        a.num_parameters = static_cast<int>(a.variables.size());
      } else if (key == ":precondition") {
        pre = &val;
      } else {
        eff = &val;
      }
    }
    if (pre) a.precondition = parse_condition(*pre, &scope);
    if (eff) parse_effect(*eff, &scope, {}, nullptr, &a);
    d_.actions.push_back(std::move(a));
  }

  // Flattens an effect tree into LiftedEffects; `vars` and `cond` are the enclosing
  // foralls and when-condition.
  void parse_effect(const SExpr& e, Scope* scope, const std::vector<int>& vars,
                    const Condition* cond, Action* a) {
    if (!e.is_list) fail(e.pos, "expected an effect in parentheses, found '" + e.symbol + "'");
    if (e.items.empty()) return;
    if (e.items[0].is_list) fail(e.items[0].pos, "expected a predicate or 'and', 'not', ...");
    const std::string& h = e.items[0].symbol;
    if (h == "and") {
      for (std::size_t i = 1; i < e.items.size(); ++i)
        parse_effect(e.items[i], scope, vars, cond, a);
    } else if (h == "forall") {
      expect_size(e, 3, "'forall'");
      const std::size_t mark = scope->visible.size();
      std::vector<int> inner = vars;
      for (int s : parse_quantified_variables(e.items[1], scope)) inner.push_back(s);
      parse_effect(e.items[2], scope, inner, cond, a);
      scope->visible.resize(mark);
    } else if (h == "when") {
      expect_size(e, 3, "'when'");
      if (cond) fail(e.pos, "nested 'when' is not allowed");
      const Condition c = parse_condition(e.items[1], scope);
      parse_conditional_body(e.items[2], scope, vars, c, a);
    } else if (h == "increase") {
      if (cond || !vars.empty())
        fail(e.pos, "action costs inside 'forall' or 'when' are not supported");
      parse_cost(e, scope, a);
    } else if (h == "decrease" || h == "assign" || h == "scale-up" || h == "scale-down") {
      fail(e.items[0].pos,
           "numeric effect '" + h + "' is not supported (only increase total-cost)");
    } else {
      add_literal(e, scope, vars, cond, a);
    }
  }

  // The body of a when: a conjunction of literals (PDDL allows no forall or when inside).
  void parse_conditional_body(const SExpr& e, Scope* scope, const std::vector<int>& vars,
                              const Condition& cond, Action* a) {
    if (head(e) == "and") {
      for (std::size_t i = 1; i < e.items.size(); ++i)
        parse_conditional_body(e.items[i], scope, vars, cond, a);
      return;
    }
    if (e.is_list && e.items.empty()) return;
    if (head(e) == "forall" || head(e) == "when")
      fail(e.pos, "'" + head(e) + "' inside 'when' is not supported");
    if (head(e) == "increase")
      fail(e.pos, "action costs inside 'forall' or 'when' are not supported");
    add_literal(e, scope, vars, &cond, a);
  }

  void add_literal(const SExpr& e, Scope* scope, const std::vector<int>& vars,
                   const Condition* cond, Action* a) {
    if (!e.is_list) fail(e.pos, "expected an effect in parentheses, found '" + e.symbol + "'");
    LiftedEffect le;
    le.variables = vars;
    if (cond) le.condition = *cond;
    le.pos = e.pos;
    const SExpr* atom = &e;
    if (head(e) == "not") {
      expect_size(e, 2, "'not'");
      atom = &e.items[1];
      le.add = false;
      expect_list(*atom, "an atom");
    }
    if (head(*atom) == "=") fail(atom->pos, "equality cannot be an effect");
    if (head(*atom) == "not" || head(*atom) == "and" || head(*atom) == "or")
      fail(atom->pos, "expected an atom");
    le.atom = parse_atom(*atom, *scope);
    a->effects.push_back(std::move(le));
  }

  void parse_cost(const SExpr& e, Scope* scope, Action* a) {
    expect_size(e, 3, "'increase'");
    const SExpr& target = e.items[1];
    if (!target.is_list || target.items.size() != 1 || head(target) != "total-cost")
      fail(target.pos, "only '(increase (total-cost) ...)' is supported");
    if (d_.find_function("total-cost") < 0 && !d_.has_action_costs)
      fail(target.pos, "'total-cost' is not declared (add it to :functions)");
    const SExpr& v = e.items[2];
    CostTerm ct;
    ct.pos = v.pos;
    if (!v.is_list) {
      bool negative = false;
      if (!parse_nonnegative_integer(v.symbol, &ct.constant, &negative) || negative)
        fail(v.pos, "action cost must be a non-negative integer, found '" + v.symbol + "'");
    } else {
      if (v.items.empty() || v.items[0].is_list)
        fail(v.pos, "expected a number or '(function ...)'");
      const std::string& fn = v.items[0].symbol;
      const int f = d_.find_function(fn);
      if (f < 0) fail(v.items[0].pos, "unknown function '" + fn + "'");
      if (fn == "total-cost") fail(v.items[0].pos, "'total-cost' cannot be an action's cost");
      const std::size_t arity = d_.functions[f].params.size();
      if (v.items.size() - 1 != arity)
        fail(v.pos, "function '" + fn + "' takes " + std::to_string(arity) + " argument" +
                        (arity == 1 ? "" : "s") + ", got " + std::to_string(v.items.size() - 1));
      ct.function = f;
      for (std::size_t i = 1; i < v.items.size(); ++i)
        ct.args.push_back(parse_term(v.items[i], *scope));
    }
    a->cost.push_back(std::move(ct));
  }

  Domain d_;
  std::map<std::string, int> constant_index_;
};

// --- problem ---------------------------------------------------------------------------------

class ProblemParser : public ParserBase {
 public:
  ProblemParser(const std::string& file, const Domain& d) : ParserBase(file), d_(d) {
    p_.file = file;
    for (const TypedName& c : d.constants) add_object(c);
  }

  Problem parse(const std::string& text) {
    std::vector<SExpr> top = detail::read_sexprs(text, file_);
    if (top.empty()) fail(TextPos{1, 1}, "empty file: expected '(define (problem NAME) ...)'");
    if (top.size() > 1) fail(top[1].pos, "unexpected text after the problem definition");
    const SExpr& def = top[0];
    if (head(def) != "define") fail(def.pos, "expected '(define (problem NAME) ...)'");
    if (def.items.size() < 2 || head(def.items[1]) != "problem")
      fail(def.items.size() < 2 ? def.end : def.items[1].pos, "expected '(problem NAME)'");
    const SExpr& pn = def.items[1];
    if (pn.items.size() != 2) fail(pn.pos, "expected '(problem NAME)'");
    p_.name = expect_symbol(pn.items[1], "the problem name");
    p_.init_pos = def.pos;

    using Handler = void (ProblemParser::*)(const SExpr&);
    static const std::map<std::string, Handler> kSections = {
        {":domain", &ProblemParser::parse_domain_ref},
        {":requirements", &ProblemParser::parse_requirements},
        {":objects", &ProblemParser::parse_objects},
        {":init", &ProblemParser::parse_init},
        {":goal", &ProblemParser::parse_goal},
        {":metric", &ProblemParser::parse_metric},
    };
    // :init and :goal name objects, so :objects is read first wherever it is written.
    std::vector<const SExpr*> order;
    std::set<std::string> seen;
    for (std::size_t i = 2; i < def.items.size(); ++i) {
      const SExpr& sec = def.items[i];
      expect_list(sec, "a section such as '(:init ...)'");
      if (sec.items.empty() || sec.items[0].is_list)
        fail(sec.pos, "expected a section keyword such as ':init'");
      const std::string& key = sec.items[0].symbol;
      if (!kSections.count(key))
        fail(sec.items[0].pos, "unknown or unsupported problem section '" + key + "'");
      if (!seen.insert(key).second) fail(sec.items[0].pos, "duplicate section '" + key + "'");
      if (key == ":objects")
        order.insert(order.begin(), &sec);
      else
        order.push_back(&sec);
    }
    for (const SExpr* sec : order) (this->*(kSections.at(sec->items[0].symbol)))(*sec);
    if (!seen.count(":domain")) fail(def.pos, "problem has no '(:domain NAME)'");
    if (!seen.count(":goal")) fail(def.pos, "problem has no ':goal'");
    std::sort(p_.init.begin(), p_.init.end());
    p_.init.erase(std::unique(p_.init.begin(), p_.init.end()), p_.init.end());
    return std::move(p_);
  }

 private:
  int lookup_object(const std::string& name) const override {
    auto it = object_index_.find(name);
    return it == object_index_.end() ? -1 : it->second;
  }
  const Domain& domain() const override { return d_; }
  std::string object_word() const override { return "object"; }

  void add_object(const TypedName& o) {
    auto it = object_index_.find(o.name);
    if (it != object_index_.end()) {
      // IPC problems often repeat the domain's constants among their objects.
      if (p_.objects[it->second].type != o.type)
        fail(o.pos, "object '" + o.name + "' declared twice with different types");
      return;
    }
    object_index_.emplace(o.name, static_cast<int>(p_.objects.size()));
    p_.objects.push_back(o);
  }

  void parse_domain_ref(const SExpr& sec) {
    expect_size(sec, 2, "':domain'");
    p_.domain_name = expect_symbol(sec.items[1], "the domain name");
    if (p_.domain_name != d_.name)
      fail(sec.items[1].pos,
           "problem is for domain '" + p_.domain_name + "', but the domain is '" + d_.name + "'");
  }

  void parse_requirements(const SExpr& sec) {
    std::vector<std::string> reqs;
    bool costs = false;
    check_requirements(sec, &reqs, &costs);
  }

  void parse_objects(const SExpr& sec) {
    for (const TypedName& o : parse_typed_list(d_, sec.items, 1, false, "an object name"))
      add_object(o);
  }

  void parse_init(const SExpr& sec) {
    p_.init_pos = sec.pos;
    Scope none;
    std::vector<TypedName> no_slots;
    none.slots = &no_slots;
    for (std::size_t i = 1; i < sec.items.size(); ++i) {
      const SExpr& e = expect_list(sec.items[i], "an initial fact '(pred obj ...)'");
      const std::string& h = head(e);
      if (h == "=") {
        parse_fluent_value(e);
        continue;
      }
      if (h == "not" || h == "and" || h == "or" || h == "forall" || h == "exists")
        fail(e.pos, "the initial state lists true atoms only; '" + h + "' is not allowed");
      const Atom a = parse_atom(e, none);
      GroundAtom g;
      g.predicate = a.predicate;
      for (const Term& t : a.args) g.args.push_back(t.index);
      p_.init.push_back(std::move(g));
    }
  }

  void parse_fluent_value(const SExpr& e) {
    expect_size(e, 3, "'='");
    const SExpr& f = e.items[1];
    if (!f.is_list || f.items.empty() || f.items[0].is_list)
      fail(f.pos, "expected '(function obj ...)'");
    const std::string& fn = f.items[0].symbol;
    const int id = d_.find_function(fn);
    if (id < 0) fail(f.items[0].pos, "unknown function '" + fn + "'");
    const std::size_t arity = d_.functions[id].params.size();
    if (f.items.size() - 1 != arity)
      fail(f.pos, "function '" + fn + "' takes " + std::to_string(arity) + " argument" +
                      (arity == 1 ? "" : "s") + ", got " + std::to_string(f.items.size() - 1));
    std::vector<ObjectId> args;
    for (std::size_t i = 1; i < f.items.size(); ++i) {
      const std::string& o = expect_symbol(f.items[i], "an object");
      const int obj = lookup_object(o);
      if (obj < 0) fail(f.items[i].pos, "undeclared object '" + o + "'");
      args.push_back(obj);
    }
    const SExpr& v = e.items[2];
    const std::string& vs = expect_symbol(v, "a number");
    std::int64_t value = 0;
    bool negative = false;
    if (!parse_nonnegative_integer(vs, &value, &negative) || negative) {
      if (!looks_numeric(vs)) fail(v.pos, "expected a number, found '" + vs + "'");
      fail(v.pos, "function values must be non-negative integers (they are action costs), found '" +
                      vs + "'");
    }
    auto key = std::make_pair(id, std::move(args));
    auto [it, inserted] = p_.function_values.emplace(key, value);
    if (!inserted && it->second != value) fail(e.pos, "'" + fn + "' is given two different values");
  }

  void parse_goal(const SExpr& sec) {
    expect_size(sec, 2, "':goal'");
    Scope scope;
    scope.slots = &p_.goal_variables;
    p_.goal = parse_condition(sec.items[1], &scope);
  }

  void parse_metric(const SExpr& sec) {
    if (sec.items.size() != 3 || sec.items[1].is_list || sec.items[1].symbol != "minimize" ||
        !sec.items[2].is_list || sec.items[2].items.size() != 1 ||
        head(sec.items[2]) != "total-cost")
      fail(sec.pos, "only ':metric minimize (total-cost)' is supported");
    if (d_.find_function("total-cost") < 0 && !d_.has_action_costs)
      fail(sec.items[2].pos, "the domain does not declare 'total-cost'");
    p_.minimize_total_cost = true;
  }

  const Domain& d_;
  Problem p_;
  std::map<std::string, int> object_index_;
};

}  // namespace

Domain parse_domain(const std::string& text, const std::string& file) {
  return DomainParser(file).parse(text);
}

Problem parse_problem(const std::string& text, const std::string& file, const Domain& domain) {
  return ProblemParser(file, domain).parse(text);
}

}  // namespace pileplan::planner
