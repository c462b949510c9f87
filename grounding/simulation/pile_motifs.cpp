// Hand-shaped piles: each kind a small construction in the table's frame, sizes drawn from the
// seed, every contact exact so that physics has nothing to correct but its own compliance.
#include "pile_motifs.h"

#include <algorithm>
#include <cmath>

namespace pileplan::grounding::piles {

namespace {

constexpr double kDeg = M_PI / 180;

Object box(const Eigen::Vector3d& extents, const Eigen::Vector3d& position,
           const Eigen::Quaterniond& orientation = Eigen::Quaterniond::Identity()) {
  Object o;
  o.shape = ShapeType::kBox;
  o.extents = extents;
  o.position = position;
  o.orientation = orientation;
  return o;
}

// A board (thickness t along its local x, width w along local y, length l along local z) in a
// vertical plane: `up` is the unit direction from its foot to its top, `normal` the unit normal
// of its face (both perpendicular to the world direction the width runs along).
Eigen::Quaterniond board_orientation(const Eigen::Vector3d& up, const Eigen::Vector3d& normal) {
  Eigen::Matrix3d r;
  r.col(0) = normal;
  r.col(1) = up.cross(normal);
  r.col(2) = up;
  return Eigen::Quaterniond(r).normalized();
}

// stack: a row of 1–4 boxes standing side by side along y, touching; the other boxes stacked on
// them round-robin, each smaller than the one below and well inside its top.
std::vector<Object> stack(int count, const Region& g, Random& rnd) {
  const int base = std::clamp((count + 2) / 3, 1, 4);
  std::vector<Object> out;
  std::vector<double> widths;
  for (int i = 0; i < base; ++i) widths.push_back(rnd.uniform(0.06, 0.10));
  double y = g.centre.y();
  for (double w : widths) y -= w / 2;
  for (int i = 0; i < base; ++i) {
    const double w = widths[std::size_t(i)], h = rnd.uniform(0.06, 0.15);
    out.push_back(box({rnd.uniform(0.08, 0.14), w, h}, {g.centre.x(), y + w / 2, g.top + h / 2}));
    y += w;
  }
  std::vector<std::size_t> column_top(static_cast<std::size_t>(base));
  for (int i = 0; i < base; ++i) column_top[std::size_t(i)] = std::size_t(i);
  for (int k = base; k < count; ++k) {
    const std::size_t c = std::size_t((k - base) % base);
    const Object below = out[column_top[c]];
    const Eigen::Vector3d e(below.extents.x() * rnd.uniform(0.6, 0.9),
                            below.extents.y() * rnd.uniform(0.6, 0.9), rnd.uniform(0.04, 0.10));
    const double dx = (below.extents.x() - e.x()) / 2 * rnd.uniform(-0.5, 0.5);
    const double dy = (below.extents.y() - e.y()) / 2 * rnd.uniform(-0.5, 0.5);
    out.push_back(box(e, {below.position.x() + dx, below.position.y() + dy,
                          below.position.z() + below.extents.z() / 2 + e.z() / 2}));
    column_top[c] = out.size() - 1;
  }
  return out;
}

// tower: Jenga-like layers of three bars, crosswise from layer to layer; a layer may lack its
// middle bar or one side bar, which leaves every bar above resting across its own centre or
// both its ends. The top layer takes what is left.
std::vector<Object> tower(int count, const Region& g, Random& rnd) {
  const double s = rnd.uniform(0.9, 1.1);
  const double length = 0.15 * s, width = 0.05 * s, height = 0.03 * s;
  std::vector<Object> out;
  for (int layer = 0; int(out.size()) < count; ++layer) {
    const int left = count - int(out.size());
    std::vector<int> slots;  // -1, 0, 1: across the layer
    if (left >= 3) {
      const double p = rnd.uniform(0, 1);
      slots = p < 0.5    ? std::vector<int>{-1, 0, 1}
              : p < 0.75 ? std::vector<int>{-1, 1}
                         : std::vector<int>{0, rnd.chance(0.5) ? -1 : 1};
    } else {
      slots = left == 1 ? std::vector<int>{0} : std::vector<int>{-1, 1};
    }
    const bool along_x = layer % 2 == 0;
    for (int slot : slots) {
      const Eigen::Vector3d extents =
          along_x ? Eigen::Vector3d(length, width, height) : Eigen::Vector3d(width, length, height);
      const Eigen::Vector3d offset =
          along_x ? Eigen::Vector3d(0, slot * width, 0) : Eigen::Vector3d(slot * width, 0, 0);
      out.push_back(box(extents, Eigen::Vector3d(g.centre.x(), g.centre.y(),
                                                 g.top + height / 2 + layer * height) +
                                     offset));
    }
  }
  return out;
}

// A board leaning `tilt` from vertical against a vertical face: the face passes through
// `face_point` with outward horizontal normal `out`; the board's foot stands on the table.
Object leaning_board(const Eigen::Vector3d& face_point, const Eigen::Vector3d& out, double tilt,
                     double thickness, double width, double length, double top) {
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up = -out * std::sin(tilt) + z * std::cos(tilt);
  const Eigen::Vector3d normal = out * std::cos(tilt) + z * std::sin(tilt);
  Eigen::Vector3d c =
      face_point + out * (length / 2 * std::sin(tilt) + thickness / 2 * std::cos(tilt));
  c.z() = top + length / 2 * std::cos(tilt) + thickness / 2 * std::sin(tilt);
  return box({thickness, width, length}, c, board_orientation(up, normal));
}

// lean: groups of a block with a board leaning on each of its two sides (±y), along x.
std::vector<Object> lean(int count, const Region& g, Random& rnd) {
  const int groups = (count + 2) / 3;
  std::vector<Object> out;
  for (int i = 0; i < groups && int(out.size()) < count; ++i) {
    const double x = g.centre.x() + (i - (groups - 1) / 2.0) * 0.15;
    const Eigen::Vector3d e(rnd.uniform(0.08, 0.10), rnd.uniform(0.10, 0.16),
                            rnd.uniform(0.15, 0.22));
    out.push_back(box(e, {x, g.centre.y(), g.top + e.z() / 2}));
    for (int side : {1, -1}) {
      if (int(out.size()) >= count) break;
      const double tilt = rnd.uniform(15, 30) * kDeg, thickness = rnd.uniform(0.012, 0.02);
      // The board's top stays 1 cm below the block's top edge: it leans on the face.
      const double length =
          std::min(rnd.uniform(0.15, 0.25), (e.z() - 0.01) / std::cos(tilt) - thickness);
      const Eigen::Vector3d out_dir(0, side, 0);
      out.push_back(leaning_board({x, g.centre.y() + side * e.y() / 2, 0}, out_dir, tilt, thickness,
                                  rnd.uniform(0.08, 0.10), length, g.top));
    }
  }
  return out;
}

// overhang: Fig. 3b (examples/scenes/fig3b_top_down.json) scaled by 0.9–1.1, then a plank on two
// pillars beside it and small boxes on the plank.
std::vector<Object> overhang(int count, const Region& g, Random& rnd) {
  const double s = rnd.uniform(0.9, 1.1);
  // C at yc; the motif spans y from D's far side (yc - 0.18 s) to A's end (yc + 0.21 s).
  const double x = count > 4 ? g.centre.x() - 0.08 : g.centre.x(), yc = g.centre.y() - 0.015 * s;
  const double t = g.top;
  std::vector<Object> out;
  out.push_back(box(Eigen::Vector3d(0.1, 0.1, 0.1) * s, {x, yc, t + 0.05 * s}));                // C
  out.push_back(box(Eigen::Vector3d(0.1, 0.1, 0.13) * s, {x, yc - 0.13 * s, t + 0.065 * s}));   // D
  out.push_back(box(Eigen::Vector3d(0.1, 0.24, 0.03) * s, {x, yc + 0.09 * s, t + 0.115 * s}));  // A
  out.push_back(box(Eigen::Vector3d(0.1, 0.16, 0.08) * s, {x, yc - 0.05 * s, t + 0.17 * s}));   // B
  if (count == 4) return out;
  const double bx = g.centre.x() + 0.08, h = rnd.uniform(0.10, 0.15);
  const double plank = rnd.uniform(0.20, 0.28), py = plank / 2 - 0.04;
  out.push_back(box({0.06, 0.06, h}, {bx, g.centre.y() - py, t + h / 2}));
  if (int(out.size()) < count)
    out.push_back(box({0.06, 0.06, h}, {bx, g.centre.y() + py, t + h / 2}));
  if (int(out.size()) < count)
    out.push_back(box({0.08, plank, 0.02}, {bx, g.centre.y(), t + h + 0.01}));
  for (int side : {-1, 1}) {
    if (int(out.size()) >= count) break;
    const double c = rnd.uniform(0.04, 0.06);
    out.push_back(box({c, c, c}, {bx, g.centre.y() + side * 0.05, t + h + 0.02 + c / 2}));
  }
  return out;
}

// One tent: board A's top front corner leans on board B's inner face near B's top; A leans
// towards +y, B towards -y, so each holds the other up. Centred at (x, y); widths along x.
void add_tent(double x, double y, const Region& g, Random& rnd, std::vector<Object>& out) {
  const double phi = rnd.uniform(20, 30) * kDeg, psi = rnd.uniform(20, 30) * kDeg;
  const double la = rnd.uniform(0.14, 0.18), t = rnd.uniform(0.012, 0.02);
  const double w = rnd.uniform(0.10, 0.12);
  // In the (y, z) plane: A's foot a0 and B's foot b0 are the corners on their facing sides.
  const Eigen::Vector2d ua(std::sin(phi), std::cos(phi)), na(std::cos(phi), -std::sin(phi));
  const Eigen::Vector2d ub(-std::sin(psi), std::cos(psi)), nb(-std::cos(psi), -std::sin(psi));
  const double span = la * std::sin(phi) + la * std::cos(phi) * std::tan(psi);  // b0 - a0
  const Eigen::Vector2d a0(y - span / 2, g.top), b0(y + span / 2, g.top);
  const double contact = (a0 + la * ua - b0).dot(ub);  // along B from its foot
  const double lb = std::max(rnd.uniform(0.14, 0.18), contact + 0.02);
  auto place = [&](const Eigen::Vector2d& foot, const Eigen::Vector2d& u, const Eigen::Vector2d& n,
                   double l) {
    const Eigen::Vector2d c = foot + l / 2 * u - t / 2 * n;
    const Eigen::Vector3d up(0, u.x(), u.y()), normal(0, n.x(), n.y());
    out.push_back(box({t, w, l}, {x, c.x(), c.y()}, board_orientation(up, normal)));
  };
  place(a0, ua, na, la);
  place(b0, ub, nb, lb);
}

// tent: up to four tents on a 2 x 2 grid; an odd object out is a box standing in a free place.
std::vector<Object> tent(int count, const Region& g, Random& rnd) {
  const int tents = count / 2;
  std::vector<Eigen::Vector2d> places;
  if (tents + count % 2 == 1) {
    places = {g.centre};
  } else if (tents + count % 2 == 2) {
    places = {g.centre + Eigen::Vector2d(0, -0.12), g.centre + Eigen::Vector2d(0, 0.12)};
  } else {
    for (double dx : {-0.08, 0.08})
      for (double dy : {-0.12, 0.12}) places.push_back(g.centre + Eigen::Vector2d(dx, dy));
  }
  std::vector<Object> out;
  for (int i = 0; i < tents; ++i)
    add_tent(places[std::size_t(i)].x(), places[std::size_t(i)].y(), g, rnd, out);
  if (count % 2 == 1) {
    const Eigen::Vector3d e(rnd.uniform(0.05, 0.08), rnd.uniform(0.05, 0.08),
                            rnd.uniform(0.05, 0.12));
    const Eigen::Vector2d p = places[std::size_t(tents)];
    out.push_back(box(e, {p.x(), p.y(), g.top + e.z() / 2}));
  }
  return out;
}

}  // namespace

Eigen::Quaterniond Random::rotation() {
  const double u1 = uniform(0, 1), u2 = uniform(0, 2 * M_PI), u3 = uniform(0, 2 * M_PI);
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  return Eigen::Quaterniond(b * std::cos(u3), a * std::sin(u2), a * std::cos(u2), b * std::sin(u3));
}

std::vector<Object> shaped_pile(PileKind kind, int count, const Region& region, Random& random) {
  switch (kind) {
    case PileKind::kStack:
      return stack(count, region, random);
    case PileKind::kTower:
      return tower(count, region, random);
    case PileKind::kLean:
      return lean(count, region, random);
    case PileKind::kOverhang:
      return overhang(count, region, random);
    case PileKind::kTent:
      return tent(count, region, random);
    case PileKind::kRandom:
      break;
  }
  return {};
}

}  // namespace pileplan::grounding::piles
