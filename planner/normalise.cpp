#include "normalise.h"

#include <algorithm>

#include "budget.h"
#include "pileplan/error.h"

namespace pileplan::planner::detail {

namespace {

bool literal_less(const Literal& a, const Literal& b) {
  return a.fact != b.fact ? a.fact < b.fact : a.value < b.value;
}

// Sorts and deduplicates a conjunction; false if it contains a fact and its negation.
bool canonical(Conjunction& c) {
  std::sort(c.begin(), c.end(), literal_less);
  c.erase(std::unique(c.begin(), c.end()), c.end());
  for (std::size_t i = 1; i < c.size(); ++i)
    if (c[i].fact == c[i - 1].fact) return false;
  return true;
}

bool conjunction_less(const Conjunction& a, const Conjunction& b) {
  return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(), literal_less);
}

void canonical(Dnf& d) {
  std::sort(d.begin(), d.end(), conjunction_less);
  d.erase(std::unique(d.begin(), d.end()), d.end());
  // The empty conjunction (true) subsumes every other disjunct.
  if (!d.empty() && d.front().empty()) d.resize(1);
}

class Converter {
 public:
  explicit Converter(const DnfContext& ctx) : ctx_(ctx) {}

  enum class Flat { Ok, False, NotFlat };

  // Fast path for the common case, a conjunction of literals: no intermediate DNFs.
  Flat flat(const Condition& c, bool positive, const std::vector<ObjectId>& b, Conjunction& out) {
    using K = Condition::Kind;
    switch (c.kind) {
      case K::True:
        return positive ? Flat::Ok : Flat::False;
      case K::Atom: {
        args_.clear();
        for (const Term& t : c.atom.args) args_.push_back(resolve(t, b));
        const AtomValue v = ctx_.evaluate(c.atom.predicate, args_, positive);
        if (v.kind == AtomValue::Kind::False) return Flat::False;
        if (v.kind == AtomValue::Kind::Literal) out.push_back(v.literal);
        return Flat::Ok;
      }
      case K::Equals:
        return (resolve(c.atom.args[0], b) == resolve(c.atom.args[1], b)) == positive ? Flat::Ok
                                                                                      : Flat::False;
      case K::Not:
        return flat(c.children[0], !positive, b, out);
      case K::And:
      case K::Or:
        if ((c.kind == K::And) != positive) return Flat::NotFlat;
        for (const Condition& ch : c.children) {
          const Flat r = flat(ch, positive, b, out);
          if (r != Flat::Ok) return r;
        }
        return Flat::Ok;
      default:
        return Flat::NotFlat;
    }
  }

  Dnf convert(const Condition& c, bool positive, std::vector<ObjectId>& b) {
    using K = Condition::Kind;
    switch (c.kind) {
      case K::True:
        return positive ? Dnf{Conjunction{}} : Dnf{};
      case K::Atom: {
        std::vector<ObjectId> args;
        args.reserve(c.atom.args.size());
        for (const Term& t : c.atom.args) args.push_back(resolve(t, b));
        const AtomValue v = ctx_.evaluate(c.atom.predicate, args, positive);
        if (v.kind == AtomValue::Kind::True) return Dnf{Conjunction{}};
        if (v.kind == AtomValue::Kind::False) return Dnf{};
        return Dnf{Conjunction{v.literal}};
      }
      case K::Equals: {
        const bool eq = resolve(c.atom.args[0], b) == resolve(c.atom.args[1], b);
        return eq == positive ? Dnf{Conjunction{}} : Dnf{};
      }
      case K::Not:
        return convert(c.children[0], !positive, b);
      case K::And:
      case K::Or: {
        const bool conj = (c.kind == K::And) == positive;
        Dnf acc = conj ? Dnf{Conjunction{}} : Dnf{};
        for (const Condition& ch : c.children) {
          if (!combine(acc, convert(ch, positive, b), conj)) break;
        }
        return acc;
      }
      case K::Imply: {
        // a → b  ≡  ¬a ∨ b;  ¬(a → b)  ≡  a ∧ ¬b.
        Dnf acc = convert(c.children[0], !positive, b);
        combine(acc, convert(c.children[1], positive, b), !positive);
        return acc;
      }
      case K::Exists:
      case K::Forall: {
        const bool conj = (c.kind == K::Forall) == positive;
        Dnf acc = conj ? Dnf{Conjunction{}} : Dnf{};
        quantify(c, 0, positive, b, conj, acc);
        for (int slot : c.variables) b[slot] = -1;
        return acc;
      }
    }
    return Dnf{};
  }

 private:
  static ObjectId resolve(const Term& t, const std::vector<ObjectId>& b) {
    return t.kind == Term::Kind::Variable ? b[t.index] : t.index;
  }

  // Returns false when the accumulator can no longer change (false for ∧, true for ∨).
  bool quantify(const Condition& c, std::size_t k, bool positive, std::vector<ObjectId>& b,
                bool conj, Dnf& acc) {
    if (k == c.variables.size()) return combine(acc, convert(c.children[0], positive, b), conj);
    const int slot = c.variables[k];
    const TypeId t = binding_type(slot);
    for (ObjectId o : (*ctx_.objects_of_type)[t]) {
      tick();
      b[slot] = o;
      if (!quantify(c, k + 1, positive, b, conj, acc)) return false;
    }
    return true;
  }

  TypeId binding_type(int slot) const { return (*ctx_.slots)[slot].type; }

  // acc := acc ∧ d (conj) or acc ∨ d.
  bool combine(Dnf& acc, Dnf d, bool conj) {
    if (!conj) {
      for (Conjunction& c : d) acc.push_back(std::move(c));
      canonical(acc);
      check(acc);
      check_memory(acc);
      return !(acc.size() == 1 && acc[0].empty());
    }
    if (d.size() == 1) {
      // The common case (one literal or a conjunction): extend every disjunct in place.
      std::erase_if(acc, [&](Conjunction& x) {
        tick();
        x.insert(x.end(), d[0].begin(), d[0].end());
        return !canonical(x);
      });
      canonical(acc);
      check_memory(acc);
      return !acc.empty();
    }
    Dnf out;
    for (const Conjunction& x : acc)
      for (const Conjunction& y : d) {
        tick();
        Conjunction z = x;
        z.insert(z.end(), y.begin(), y.end());
        if (canonical(z)) out.push_back(std::move(z));
        check(out);
      }
    canonical(out);
    check_memory(out);
    acc = std::move(out);
    return !acc.empty();
  }

  void tick() const {
    if (ctx_.budget) ctx_.budget->tick();
  }
  // A normal form is held only while its operator is built: checked against the memory
  // limit, not charged. Linear in the disjuncts, as is the combination that produced them.
  void check_memory(const Dnf& d) const {
    if (!ctx_.budget) return;
    std::size_t bytes = Budget::vector_bytes(d.size(), sizeof(Conjunction));
    for (const Conjunction& c : d) bytes += Budget::vector_bytes(c.size(), sizeof(Literal));
    ctx_.budget->check_transient(bytes);
  }

  void check(const Dnf& d) const {
    if (d.size() > kMaxDisjuncts)
      throw Error(SourceLocation{ctx_.file, ctx_.where.line, ctx_.where.column, ""},
                  ctx_.what + " has more than " + std::to_string(kMaxDisjuncts) +
                      " disjuncts in disjunctive normal form; not supported");
  }

  const DnfContext& ctx_;
  std::vector<ObjectId> args_;
};

}  // namespace

Dnf to_dnf(const Condition& c, bool positive, std::vector<ObjectId>& binding,
           const DnfContext& ctx) {
  Converter conv(ctx);
  Conjunction flat;
  switch (conv.flat(c, positive, binding, flat)) {
    case Converter::Flat::Ok:
      if (!canonical(flat)) return Dnf{};
      return Dnf{std::move(flat)};
    case Converter::Flat::False:
      return Dnf{};
    case Converter::Flat::NotFlat:
      break;
  }
  Dnf d = conv.convert(c, positive, binding);
  canonical(d);
  return d;
}

}  // namespace pileplan::planner::detail
