// The removal test on static equilibrium, over the friction and mass cases a robot cannot tell
// apart, and the support graph it gives.
#include "pileplan/grounding/equilibrium_support.h"

#include <algorithm>
#include <cmath>
#include <future>
#include <map>
#include <memory>
#include <numbers>
#include <set>
#include <sstream>

#include "pileplan/error.h"

namespace pileplan::grounding {

void EquilibriumSupportParams::validate() const {
  auto bad = [](const char* field, const std::string& why) {
    throw Error(SourceLocation{"", 0, 0, field}, why);
  };
  equilibrium.validate();
  if (!std::isfinite(patches.margin) || patches.margin < 0) bad("margin", "must be >= 0 metres");
  if (patches.cylinder_sides < 6 || patches.cylinder_sides > 128)
    bad("cylinder_sides", "must be between 6 and 128");
  if (!std::isfinite(patches.rolling_resistance) || patches.rolling_resistance < 0 ||
      patches.rolling_resistance > 0.05)
    bad("rolling_resistance", "must be in [0, 0.05] metres");
  if (!std::isfinite(patches.flat_cap_deg) || patches.flat_cap_deg < 0 ||
      patches.flat_cap_deg >= 45)
    bad("flat_cap_deg", "must be in [0, 45) degrees");
  if (!std::isfinite(patches.side_line_deg) || patches.side_line_deg <= 0 ||
      patches.side_line_deg > 45)
    bad("side_line_deg", "must be in (0, 45] degrees");
  if (!std::isfinite(friction_low) || friction_low < 0) bad("friction_low", "must be >= 0");
  if (!std::isfinite(friction_high) || friction_high < friction_low || friction_high > 10)
    bad("friction_high", "must be at least friction_low and at most 10");
  if (!std::isfinite(mass_perturbation) || mass_perturbation < 0 || mass_perturbation >= 1)
    bad("mass_perturbation", "must be in [0, 1)");
  if (!std::isfinite(tilt_deg) || tilt_deg < 0 || tilt_deg > 20)
    bad("tilt_deg", "must be in [0, 20] degrees");
  if (rest_friction_steps < 0 || rest_friction_steps > 100)
    bad("rest_friction_steps", "must be between 0 and 100");
  if (local_threshold < 1) bad("local_threshold", "must be positive");
  if (local_hops < 1) bad("local_hops", "must be positive");
}

std::vector<std::pair<int, int>> reduce_support_clusters(
    int n, const std::vector<std::pair<int, int>>& edges,
    const std::vector<std::pair<int, int>>& touching) {
  const auto nn = static_cast<std::size_t>(n);
  std::vector<std::vector<int>> out_edges(nn);
  for (const auto& [a, b] : edges)
    if (a != b) out_edges[static_cast<std::size_t>(a)].push_back(b);
  // reach[a][b]: a path a -> ... -> b of one or more edges.
  std::vector<std::vector<char>> reach(nn, std::vector<char>(nn, 0));
  for (int s = 0; s < n; ++s) {
    std::vector<int> stack(out_edges[static_cast<std::size_t>(s)]);
    auto& row = reach[static_cast<std::size_t>(s)];
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      if (row[static_cast<std::size_t>(v)]) continue;
      row[static_cast<std::size_t>(v)] = 1;
      for (int w : out_edges[static_cast<std::size_t>(v)]) stack.push_back(w);
    }
  }
  auto r = [&](int a, int b) {
    return reach[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)] != 0;
  };
  std::vector<int> cluster(nn);
  for (int i = 0; i < n; ++i) {
    cluster[static_cast<std::size_t>(i)] = i;
    for (int j = 0; j < i; ++j)
      if (r(i, j) && r(j, i)) {
        cluster[static_cast<std::size_t>(i)] = cluster[static_cast<std::size_t>(j)];
        break;
      }
  }
  auto c = [&](int i) { return cluster[static_cast<std::size_t>(i)]; };
  std::set<std::pair<int, int>> touch;
  for (const auto& [a, b] : touching) touch.insert({a, b}), touch.insert({b, a});

  std::map<std::pair<int, int>, std::vector<std::pair<int, int>>> groups;
  for (const auto& [a, b] : edges) {
    if (a == b) continue;
    if (c(a) != c(b)) {
      bool redundant = false;
      for (int z = 0; z < n && !redundant; ++z)
        redundant = c(z) != c(a) && c(z) != c(b) && r(a, z) && r(z, b);
      if (redundant) continue;
    }
    groups[{c(a), c(b)}].push_back({a, b});
  }
  std::vector<std::pair<int, int>> kept_all;
  for (const auto& [key, group] : groups) {
    std::vector<std::pair<int, int>> touching_edges;
    for (const auto& e : group)
      if (touch.count(e)) touching_edges.push_back(e);
    bool use_touching = !touching_edges.empty();
    if (use_touching && key.first == key.second) {
      // Inside a cluster the touching edges must still join every member to every other.
      std::vector<std::vector<int>> adj(nn);
      for (const auto& [a, b] : touching_edges) adj[static_cast<std::size_t>(a)].push_back(b);
      for (const auto& [a, b] : group) {
        std::vector<char> seen(nn, 0);
        std::vector<int> stack(adj[static_cast<std::size_t>(a)]);
        bool found = false;
        while (!stack.empty() && !found) {
          const int v = stack.back();
          stack.pop_back();
          if (seen[static_cast<std::size_t>(v)]) continue;
          seen[static_cast<std::size_t>(v)] = 1;
          found = v == b;
          for (int w : adj[static_cast<std::size_t>(v)]) stack.push_back(w);
        }
        use_touching = use_touching && found;
      }
    }
    const auto& kept = use_touching ? touching_edges : group;
    kept_all.insert(kept_all.end(), kept.begin(), kept.end());
  }
  std::sort(kept_all.begin(), kept_all.end());
  kept_all.erase(std::unique(kept_all.begin(), kept_all.end()), kept_all.end());
  return kept_all;
}

namespace {

using Role = EquilibriumProblem::Role;

struct Pile {
  const Scene& scene;
  const std::vector<ContactPatch>& patches;
  std::vector<std::vector<int>> neighbours;  // movable neighbours of each object, sorted
  std::vector<int> movable;
  // What the removal test takes away: movable objects, and static ones that something touches
  // (a stand that a board leans on supports it as much as a box would) but that nothing rests
  // on. A surface is not taken away, as in the removal truth: everything on it would fall.
  std::vector<int> removable;

  Pile(const Scene& s, const std::vector<ContactPatch>& p, const std::set<int>& surfaces)
      : scene(s), patches(p) {
    neighbours.resize(s.objects.size());
    for (const auto& patch : p) {
      const auto a = static_cast<std::size_t>(patch.a), b = static_cast<std::size_t>(patch.b);
      if (!s.objects[b].is_static) neighbours[a].push_back(patch.b);
      if (!s.objects[a].is_static) neighbours[b].push_back(patch.a);
    }
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      std::sort(neighbours[i].begin(), neighbours[i].end());
      neighbours[i].erase(std::unique(neighbours[i].begin(), neighbours[i].end()),
                          neighbours[i].end());
      if (!s.objects[i].is_static) movable.push_back(static_cast<int>(i));
      if (!s.objects[i].is_static ||
          (!neighbours[i].empty() && !surfaces.count(static_cast<int>(i))))
        removable.push_back(static_cast<int>(i));
    }
  }

  // Movable objects within `hops` of `from` through movable neighbours, not through `skip`.
  std::vector<char> around(const std::vector<int>& from, int hops,
                           const std::vector<char>& skip) const {
    std::vector<char> in(scene.objects.size(), 0);
    std::vector<int> frontier;
    for (int f : from) frontier.push_back(f);
    for (int h = 0; h < hops && !frontier.empty(); ++h) {
      std::vector<int> next;
      for (int v : frontier)
        for (int w : neighbours[static_cast<std::size_t>(v)])
          if (!skip[static_cast<std::size_t>(w)] && !in[static_cast<std::size_t>(w)]) {
            in[static_cast<std::size_t>(w)] = 1;
            next.push_back(w);
          }
      frontier = std::move(next);
    }
    return in;
  }
};

struct CaseResult {
  std::set<std::pair<int, int>> relation;  // (x, y): y fell when x was removed
  std::vector<int> unstable;
};

// The removal test for every mass case of `lp` at once: per X, the cases go in step, and cases
// whose cascades have taken the same objects away so far share each solve (one LP per
// component, re-solved per case from the last basis). Each round asks, cheapest first:
//  1. the objects next to what is gone, with the rest of the pile pinned to the reference
//     solution: if they can rest so, the whole pile can (nothing else feels a change);
//  2. the same objects with the rest held as walls: what cannot rest even so falls;
//  3. the whole part of the pile that can change, the rest held as walls.
std::vector<CaseResult> removal_test(const Pile& pile, EquilibriumLp& lp,
                                     const EquilibriumSupportParams& params,
                                     const std::vector<int>& only) {
  const std::size_t n = pile.scene.objects.size();
  const int num_cases = lp.num_mass_cases();
  std::vector<int> all_cases(static_cast<std::size_t>(num_cases));
  for (int m = 0; m < num_cases; ++m) all_cases[static_cast<std::size_t>(m)] = m;
  std::vector<CaseResult> out(static_cast<std::size_t>(num_cases));
  const auto base = lp.solve_reference(all_cases);
  std::vector<std::vector<char>> unstable(static_cast<std::size_t>(num_cases),
                                          std::vector<char>(n, 0));
  for (int m = 0; m < num_cases; ++m) {
    out[static_cast<std::size_t>(m)].unstable = base[static_cast<std::size_t>(m)].cannot_rest;
    for (int u : base[static_cast<std::size_t>(m)].cannot_rest)
      unstable[static_cast<std::size_t>(m)][static_cast<std::size_t>(u)] = 1;
  }

  struct Cascade {
    std::vector<char> gone, region;
    std::vector<int> fallen;
    bool done = false;
  };
  std::vector<Role> roles(n, Role::kFixed);
  for (int x : only) {
    if (pile.neighbours[static_cast<std::size_t>(x)].empty()) continue;  // nothing leans on it
    std::vector<char> gone(n, 0);
    gone[static_cast<std::size_t>(x)] = 1;
    const bool surface = pile.scene.objects[static_cast<std::size_t>(x)].is_static;
    // The part of the pile that can change: what touches x, transitively (a neighbourhood of
    // it in large piles).
    const std::vector<char> component = pile.around({x}, static_cast<int>(n), gone);
    const auto size = static_cast<int>(std::count(component.begin(), component.end(), 1));
    const bool local = size > params.local_threshold;
    const std::vector<char> region = local ? pile.around({x}, params.local_hops, gone) : component;
    std::vector<Cascade> cascades(static_cast<std::size_t>(num_cases), Cascade{gone, region, {}});

    // Roles for one cascade: gone, solved where `solved`, the other movable objects `rest`.
    auto set_roles = [&](const Cascade& c, const std::vector<char>& solved, Role rest) {
      for (std::size_t i = 0; i < n; ++i)
        roles[i] = pile.scene.objects[i].is_static
                       ? (surface && static_cast<int>(i) == x ? Role::kGone : Role::kFixed)
                   : c.gone[i] ? Role::kGone
                   : solved[i] ? Role::kSolved
                               : rest;
    };
    // Falls of case m in a result: what cannot rest that could with the whole pile there.
    auto falls_of = [&](int m, const EquilibriumResult& r) {
      std::vector<int> falls;
      for (int y : r.cannot_rest)
        if (!unstable[static_cast<std::size_t>(m)][static_cast<std::size_t>(y)]) falls.push_back(y);
      return falls;
    };
    auto fall = [&](Cascade& c, const std::vector<int>& falls) {
      for (int y : falls) {
        c.gone[static_cast<std::size_t>(y)] = 1;
        c.region[static_cast<std::size_t>(y)] = 0;
        c.fallen.push_back(y);
      }
      if (local) {
        const std::vector<char> more = pile.around(falls, params.local_hops, c.gone);
        for (std::size_t i = 0; i < n; ++i) c.region[i] = c.region[i] || more[i];
      }
    };

    for (;;) {
      std::vector<int> pending;
      for (int m = 0; m < num_cases; ++m)
        if (!cascades[static_cast<std::size_t>(m)].done) pending.push_back(m);
      if (pending.empty()) break;
      while (!pending.empty()) {
        const Cascade lead = cascades[static_cast<std::size_t>(pending.front())];
        std::vector<int> group, rest;
        for (int m : pending) {
          const Cascade& c = cascades[static_cast<std::size_t>(m)];
          (c.gone == lead.gone && c.region == lead.region ? group : rest).push_back(m);
        }
        pending = std::move(rest);
        // 1. Next to what is gone, the rest pinned.
        std::vector<char> near(n, 0);
        for (std::size_t g = 0; g < n; ++g)
          if (lead.gone[g])
            for (int w : pile.neighbours[g])
              if (!lead.gone[static_cast<std::size_t>(w)]) near[static_cast<std::size_t>(w)] = 1;
        set_roles(lead, near, Role::kPinned);
        const auto pinned = lp.solve(roles, group);
        std::vector<int> open;
        for (std::size_t g = 0; g < group.size(); ++g) {
          if (falls_of(group[g], pinned[g]).empty())
            cascades[static_cast<std::size_t>(group[g])].done = true;
          else
            open.push_back(group[g]);
        }
        if (open.empty()) continue;
        // 2. The same, the rest as walls.
        set_roles(lead, near, Role::kFixed);
        const auto walled = lp.solve(roles, open);
        std::vector<int> whole;
        for (std::size_t g = 0; g < open.size(); ++g) {
          const std::vector<int> falls = falls_of(open[g], walled[g]);
          if (falls.empty())
            whole.push_back(open[g]);
          else
            fall(cascades[static_cast<std::size_t>(open[g])], falls);
        }
        if (whole.empty()) continue;
        // 3. The whole part that can change.
        set_roles(lead, lead.region, Role::kFixed);
        const auto all = lp.solve(roles, whole);
        for (std::size_t g = 0; g < whole.size(); ++g) {
          Cascade& c = cascades[static_cast<std::size_t>(whole[g])];
          const std::vector<int> falls = falls_of(whole[g], all[g]);
          if (falls.empty())
            c.done = true;
          else
            fall(c, falls);
        }
      }
    }
    for (int m = 0; m < num_cases; ++m)
      for (int y : cascades[static_cast<std::size_t>(m)].fallen)
        out[static_cast<std::size_t>(m)].relation.insert({x, y});
  }
  return out;
}

// What falls, per mass case, when x is gone while a hand holds `held` in place: what a safe
// lift of x that secures `held` would still drop. A simple cascade over the part of the pile
// that can change (a neighbourhood in large piles); `unstable[m]` as in the removal test.
std::vector<std::vector<int>> falls_while_held(const Pile& pile, EquilibriumLp& lp,
                                               const EquilibriumSupportParams& params, int x,
                                               int held,
                                               const std::vector<std::vector<char>>& unstable) {
  const std::size_t n = pile.scene.objects.size();
  std::vector<char> skip(n, 0);
  skip[static_cast<std::size_t>(x)] = skip[static_cast<std::size_t>(held)] = 1;
  const std::vector<char> component = pile.around({x}, static_cast<int>(n), skip);
  const auto size = static_cast<int>(std::count(component.begin(), component.end(), 1));
  const std::vector<char> region =
      size > params.local_threshold ? pile.around({x}, params.local_hops, skip) : component;
  auto roles_for = [&](const std::vector<char>& gone) {
    std::vector<Role> roles(n, Role::kFixed);
    for (std::size_t i = 0; i < n; ++i) {
      if (gone[i])
        roles[i] = Role::kGone;
      else if (!pile.scene.objects[i].is_static && region[i] && static_cast<int>(i) != held)
        roles[i] = Role::kSolved;
    }
    return roles;
  };
  auto falls_of = [&](std::size_t m, const EquilibriumResult& r) {
    std::vector<int> falls;
    for (int y : r.cannot_rest)
      if (!unstable[m][static_cast<std::size_t>(y)]) falls.push_back(y);
    return falls;
  };
  std::vector<char> first(n, 0);
  first[static_cast<std::size_t>(x)] = 1;
  // Mostly nothing falls: one solve for all cases says so.
  std::vector<int> cases(unstable.size());
  for (std::size_t m = 0; m < cases.size(); ++m) cases[m] = static_cast<int>(m);
  const auto firsts = lp.solve(roles_for(first), cases);
  std::vector<std::vector<int>> out(unstable.size());
  for (std::size_t m = 0; m < unstable.size(); ++m) {
    std::vector<int> falls = falls_of(m, firsts[m]);
    std::vector<char> gone = first;
    while (!falls.empty()) {
      for (int y : falls) {
        gone[static_cast<std::size_t>(y)] = 1;
        out[m].push_back(y);
      }
      falls = falls_of(m, lp.solve(roles_for(gone), static_cast<int>(m)));
    }
    std::sort(out[m].begin(), out[m].end());
  }
  return out;
}

// The lowest friction on the ladder from friction_low to friction_high at which the pile, as
// seen, can rest (nominal masses): at friction_low when everything rests there, or when no
// friction lets more rest; where some object rests at no step, the lowest at which as few
// cannot rest as at friction_high.
double rest_friction(const Scene& scene, const std::vector<ContactPatch>& patches,
                     const std::vector<double>& masses, const EquilibriumSupportParams& params) {
  const int steps = params.rest_friction_steps;
  auto cannot_rest = [&](double mu) {
    EquilibriumParams eq = params.equilibrium;
    eq.friction = mu;
    EquilibriumLp lp(scene, patches, masses, eq);
    return lp.solve_reference({0}).front().cannot_rest.size();
  };
  const std::size_t low = cannot_rest(params.friction_low);
  if (low == 0 || steps == 0) return params.friction_low;
  const std::size_t high = cannot_rest(params.friction_high);
  if (high >= low) return params.friction_low;  // what cannot rest, friction does not help
  for (int k = 1; k < steps; ++k) {
    const double mu =
        params.friction_low + (params.friction_high - params.friction_low) * k / steps;
    if (cannot_rest(mu) <= high) return mu;
  }
  return params.friction_high;
}

std::string case_name(const EquilibriumCase& c) {
  std::ostringstream s;
  s << "friction " << c.friction << ", " << c.masses << " masses";
  if (!c.tilt.empty()) s << ", " << c.tilt;
  return s.str();
}

}  // namespace

EquilibriumSupport equilibrium_support(const Scene& scene, const EquilibriumSupportParams& params) {
  params.validate();
  validate_scene(scene);
  const int n = static_cast<int>(scene.objects.size());
  EquilibriumSupport out;
  std::vector<std::string> names;
  for (const auto& o : scene.objects) names.push_back(o.id);
  out.graph = SupportGraph(names);
  out.patches = find_contact_patches(scene, params.patches);
  // Static surfaces support what rests on them: a contact whose normal points up into it.
  std::set<std::pair<int, int>> surface;
  for (const ContactPatch& p : out.patches) {
    const bool sa = scene.objects[static_cast<std::size_t>(p.a)].is_static;
    const bool sb = scene.objects[static_cast<std::size_t>(p.b)].is_static;
    if (sa && !sb && p.normal.z() > 0.5) surface.insert({p.a, p.b});
    if (sb && !sa && -p.normal.z() > 0.5) surface.insert({p.b, p.a});
  }
  std::set<int> surfaces;
  for (const auto& e : surface) surfaces.insert(e.first);
  const Pile pile(scene, out.patches, surfaces);

  // Masses per case: nominal, and scaled by 1 ± p from the lowest object to the highest.
  std::vector<double> nominal(static_cast<std::size_t>(n), 0);
  for (int i = 0; i < n; ++i)
    nominal[static_cast<std::size_t>(i)] =
        scene.objects[static_cast<std::size_t>(i)].mass_or(params.equilibrium.default_density);
  std::vector<double> height_rank(static_cast<std::size_t>(n), 0.5);
  {
    std::vector<int> order = pile.movable;
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return scene.objects[static_cast<std::size_t>(a)].position.z() <
             scene.objects[static_cast<std::size_t>(b)].position.z();
    });
    for (std::size_t k = 0; k < order.size() && order.size() > 1; ++k)
      height_rank[static_cast<std::size_t>(order[k])] =
          static_cast<double>(k) / static_cast<double>(order.size() - 1);
  }
  struct MassCase {
    std::string name;
    std::vector<double> masses;
  };
  std::vector<MassCase> mass_cases{{"nominal", nominal}};
  if (params.mass_perturbation > 0) {
    for (double sign : {1.0, -1.0}) {
      MassCase mc{sign > 0 ? "top-heavy" : "bottom-heavy", nominal};
      for (int i = 0; i < n; ++i)
        mc.masses[static_cast<std::size_t>(i)] *=
            1 +
            sign * params.mass_perturbation * (2 * height_rank[static_cast<std::size_t>(i)] - 1);
      mass_cases.push_back(std::move(mc));
    }
  }
  // The cases start at the lowest friction the pile rests at: the pile is seen at rest, so a
  // lower one (one coefficient for the pile) is ruled out, and there everything would rest only
  // just and fall without anything it touches.
  double rest = params.friction_low;
  if (params.friction_high > params.friction_low)
    rest = rest_friction(scene, out.patches, nominal, params);
  std::vector<double> frictions{rest};
  if (params.friction_high > rest) frictions.push_back(params.friction_high);
  std::vector<std::vector<double>> masses;
  for (const MassCase& mc : mass_cases) masses.push_back(mc.masses);

  // The tilted cases (gravity tilted towards ±x, ±y, at the lowest friction the pile rests at:
  // below it, tilting says nothing the observation has not ruled out) depend on nothing
  // the upright ones find: their removal test runs beside them on a thread of its own, with
  // its own LP solver (CLP instances share no state), and its results join in a fixed order.
  std::vector<const char*> tilt_names;
  std::future<std::vector<CaseResult>> tilted;
  if (params.tilt_deg > 0) {
    const double t = std::sin(params.tilt_deg * std::numbers::pi / 180);
    const std::pair<Eigen::Vector2d, const char*> directions[] = {
        {{-t, 0}, "+x"}, {{t, 0}, "-x"}, {{0, -t}, "+y"}, {{0, t}, "-y"}};
    std::vector<Eigen::Vector2d> tilts;
    for (const auto& [tilt, name] : directions) {
      tilts.push_back(tilt);
      tilt_names.push_back(name);
    }
    EquilibriumParams eq = params.equilibrium;
    eq.friction = rest;
    // It only reads what the upright cases read too (scene, contact patches, pile); deferred
    // (run at the join) where no thread can be had.
    const std::vector<ContactPatch>& patches = out.patches;
    tilted = std::async(std::launch::async | std::launch::deferred, [&scene, &patches, &pile,
                                                                     &params, &nominal, eq, tilts] {
      EquilibriumLp lp(scene, patches, std::vector<std::vector<double>>(tilts.size(), nominal), eq,
                       tilts);
      return removal_test(pile, lp, params, pile.removable);
    });
  }

  // Per case: whether y fell without x; a case in which y cannot rest even with the whole
  // pile there says nothing about y. Falls only shrink as friction grows, so a higher friction
  // needs testing only where a lower one found falls.
  std::vector<std::vector<CaseResult>> by_friction;  // [friction][mass case]
  std::vector<int> candidates = pile.removable;
  std::vector<std::unique_ptr<EquilibriumLp>> lps;  // per friction; the safe lifts' check
                                                    // below uses the lowest's again
  for (double mu : frictions) {
    EquilibriumParams eq = params.equilibrium;
    eq.friction = mu;
    lps.push_back(std::make_unique<EquilibriumLp>(scene, out.patches, masses, eq));
    by_friction.push_back(removal_test(pile, *lps.back(), params, candidates));
    // Objects that could not rest here may rest at the higher friction, and then fall
    // without something: test everything again.
    bool any_unstable = false;
    std::set<int> with_falls;
    for (const CaseResult& r : by_friction.back()) {
      any_unstable = any_unstable || !r.unstable.empty();
      for (const auto& e : r.relation) with_falls.insert(e.first);
    }
    if (!any_unstable) candidates.assign(with_falls.begin(), with_falls.end());
  }
  std::vector<CaseResult> results;
  for (std::size_t m = 0; m < mass_cases.size(); ++m)
    for (std::size_t f = 0; f < frictions.size(); ++f) {
      out.cases.push_back({frictions[f], mass_cases[m].name, {}});
      results.push_back(std::move(by_friction[f][m]));
    }
  const std::size_t upright_cases = results.size();
  if (tilted.valid()) {
    std::ostringstream deg;
    deg << params.tilt_deg;
    for (const char* name : tilt_names)
      out.cases.push_back(
          {rest, "nominal", "gravity tilted " + deg.str() + " deg towards " + name});
    for (CaseResult& r : tilted.get()) results.push_back(std::move(r));
  }
  const std::size_t num_cases = results.size();
  out.unstable = results.front().unstable;
  enum class Verdict : unsigned char { kStays, kFalls, kUninformative };
  std::map<std::pair<int, int>, std::vector<Verdict>> holds;
  for (std::size_t k = 0; k < num_cases; ++k)
    for (const auto& e : results[k].relation) holds[e];
  for (auto& [e, v] : holds)
    for (std::size_t k = 0; k < num_cases; ++k) {
      const auto& u = results[k].unstable;
      v.push_back(std::binary_search(u.begin(), u.end(), e.second) ? Verdict::kUninformative
                  : results[k].relation.count(e)                   ? Verdict::kFalls
                  : k >= upright_cases                             ? Verdict::kUninformative
                                                                   : Verdict::kStays);
    }

  std::vector<std::pair<int, int>> edges(surface.begin(), surface.end());
  std::vector<std::pair<int, int>> touching;
  for (const ContactPatch& p : out.patches) touching.emplace_back(p.a, p.b);
  for (const auto& [e, v] : holds) edges.push_back(e);
  const auto reduced = reduce_support_clusters(n, edges, touching);
  const std::set<std::pair<int, int>> kept(reduced.begin(), reduced.end());

  for (const auto& e : reduced) {
    SupportEdge edge{e.first, e.second, SupportLabel::kCertain, {}};
    auto it = holds.find(e);
    if (it != holds.end() &&
        std::count(it->second.begin(), it->second.end(), Verdict::kStays) > 0) {
      edge.label = SupportLabel::kUncertain;
      std::string falls, stays;
      for (std::size_t k = 0; k < num_cases; ++k) {
        if (it->second[k] == Verdict::kUninformative) continue;
        std::string& list = it->second[k] == Verdict::kFalls ? falls : stays;
        list += (list.empty() ? "" : "; ") + case_name(out.cases[k]);
      }
      edge.reason = "falls without " + names[static_cast<std::size_t>(e.first)] + " at " + falls +
                    "; stays at " + stays;
      out.reasons.push_back({e, edge.reason});
    }
    // Mutual support: each holds the other up, so lifting either needs the other secured.
    if (kept.count({e.second, e.first}) && edge.label == SupportLabel::kCertain) {
      edge.label = SupportLabel::kUncertain;
      edge.reason = "mutual support with " + names[static_cast<std::size_t>(e.second)] +
                    ": lifting one needs the other secured";
      out.reasons.push_back({e, edge.reason});
    }
    out.graph.add_edge(edge);
  }
  // A safe lift of x secures y; what rests on x as well as on y may still fall then, though the
  // reduction dropped x -> z for the path through y. Planning keeps x -> z (uncertain), so that
  // the planner takes z away first instead of lifting x with only y secured.
  {
    std::vector<std::vector<char>> unstable_low(mass_cases.size(), std::vector<char>(n, 0));
    for (std::size_t m = 0; m < mass_cases.size(); ++m)
      for (int u : results[m * frictions.size()].unstable)
        unstable_low[m][static_cast<std::size_t>(u)] = 1;
    std::vector<SupportEdge> uncertain;
    for (const SupportEdge& e : out.graph.edges())
      if (e.label == SupportLabel::kUncertain &&
          !scene.objects[static_cast<std::size_t>(e.from)].is_static &&
          !scene.objects[static_cast<std::size_t>(e.to)].is_static)
        uncertain.push_back(e);
    std::set<std::pair<int, int>> found;
    for (const SupportEdge& e : uncertain) {
      const auto falls = falls_while_held(pile, *lps.front(), params, e.from, e.to, unstable_low);
      std::set<int> any;
      for (const auto& f : falls) any.insert(f.begin(), f.end());
      for (int z : any) {
        if (z == e.to || out.graph.has_edge(e.from, z) || !found.insert({e.from, z}).second)
          continue;
        SupportEdge edge{e.from, z, SupportLabel::kUncertain, {}};
        std::ostringstream why;
        why << names[static_cast<std::size_t>(z)] << " falls without "
            << names[static_cast<std::size_t>(e.from)] << " even while "
            << names[static_cast<std::size_t>(e.to)] << " is held (friction " << frictions.front()
            << ")";
        edge.reason = why.str();
        out.held_falls.push_back(edge);
      }
    }
    std::sort(out.held_falls.begin(), out.held_falls.end(),
              [](const SupportEdge& a, const SupportEdge& b) {
                return std::pair(a.from, a.to) < std::pair(b.from, b.to);
              });
  }
  // An object that cannot be at rest in the analysis (it may be moving, or rest on what the
  // shapes do not show) still lies on what is below it: uncertain support from each, so that a
  // plan secures it rather than finds no supporter at all.
  for (int y : out.unstable) {
    if (!out.graph.supporters(y).empty()) continue;
    for (const ContactPatch& p : out.patches) {
      if (p.a != y && p.b != y) continue;
      const int x = p.a == y ? p.b : p.a;
      const double up_into_y = p.a == y ? -p.normal.z() : p.normal.z();
      if (up_into_y <= 0.1 || out.graph.has_edge(x, y)) continue;
      SupportEdge edge{x, y, SupportLabel::kUncertain, {}};
      edge.reason = names[static_cast<std::size_t>(y)] +
                    " cannot be at rest in the analysis (nominal case); it lies on " +
                    names[static_cast<std::size_t>(x)];
      out.reasons.push_back({{x, y}, edge.reason});
      out.graph.add_edge(edge);
    }
  }
  // What rests on a surface only through others gets it as a supporter for planning (a lift
  // needs one), beside the graph: nothing in the pile holds it up alone. The surfaces of each
  // group of touching movable objects, found once.
  {
    std::vector<int> group(static_cast<std::size_t>(n), -1);
    std::vector<std::set<int>> group_surfaces;
    for (int start : pile.movable) {
      if (group[static_cast<std::size_t>(start)] >= 0) continue;
      const int g = static_cast<int>(group_surfaces.size());
      group_surfaces.emplace_back();
      std::vector<int> stack{start};
      group[static_cast<std::size_t>(start)] = g;
      while (!stack.empty()) {
        const int v = stack.back();
        stack.pop_back();
        for (int w : pile.neighbours[static_cast<std::size_t>(v)])
          if (group[static_cast<std::size_t>(w)] < 0) {
            group[static_cast<std::size_t>(w)] = g;
            stack.push_back(w);
          }
      }
    }
    std::vector<std::vector<int>> below(static_cast<std::size_t>(n));  // what pushes y up
    for (const ContactPatch& p : out.patches) {
      const auto a = static_cast<std::size_t>(p.a), b = static_cast<std::size_t>(p.b);
      if (surfaces.count(p.a) && group[b] >= 0) group_surfaces[std::size_t(group[b])].insert(p.a);
      if (surfaces.count(p.b) && group[a] >= 0) group_surfaces[std::size_t(group[a])].insert(p.b);
      if (p.normal.z() > 0.1) below[b].push_back(p.a);
      if (-p.normal.z() > 0.1) below[a].push_back(p.b);
    }
    for (int y : pile.movable) {
      if (!out.graph.supporters(y).empty()) continue;
      std::string through;
      for (int w : below[static_cast<std::size_t>(y)])
        through += (through.empty() ? "" : ", ") + names[static_cast<std::size_t>(w)];
      for (int x : group_surfaces[static_cast<std::size_t>(group[static_cast<std::size_t>(y)])]) {
        SupportEdge edge{x, y, SupportLabel::kCertain, {}};
        edge.reason = names[static_cast<std::size_t>(y)] + " rests on " +
                      names[static_cast<std::size_t>(x)] + " through " +
                      (through.empty() ? std::string("others") : through) +
                      ", none of which it needs alone";
        out.grounded.push_back(std::move(edge));
      }
    }
  }
  std::sort(out.reasons.begin(), out.reasons.end());
  return out;
}

}  // namespace pileplan::grounding
