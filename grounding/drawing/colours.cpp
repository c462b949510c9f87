// The colours of pictures: a palette of distinct hues for objects, grey for static surfaces,
// and overlay colours that stay apart from the palette (dark, saturated, with a white halo).
#include <array>
#include <cmath>

#include "pileplan/error.h"
#include "pileplan/grounding/scene_drawing.h"

namespace pileplan::grounding {

namespace {

constexpr Rgb hex(unsigned v) {
  return {((v >> 16) & 0xff) / 255.0, ((v >> 8) & 0xff) / 255.0, (v & 0xff) / 255.0};
}

// Tableau-like hues, ordered so that neighbours in the scene differ most.
constexpr std::array<Rgb, 12> kPalette{hex(0x4e79a7), hex(0xf28e2b), hex(0x59a14f), hex(0xe15759),
                                       hex(0xb07aa1), hex(0xedc948), hex(0x76b7b2), hex(0xff9da7),
                                       hex(0x9c755f), hex(0xb6992d), hex(0xa0cbe8), hex(0xd37295)};

// HSV with h in degrees.
Rgb hsv(double h, double s, double v) {
  const double c = v * s, hp = std::fmod(h, 360.0) / 60.0;
  const double x = c * (1 - std::abs(std::fmod(hp, 2.0) - 1));
  Rgb rgb;
  if (hp < 1)
    rgb = {c, x, 0};
  else if (hp < 2)
    rgb = {x, c, 0};
  else if (hp < 3)
    rgb = {0, c, x};
  else if (hp < 4)
    rgb = {0, x, c};
  else if (hp < 5)
    rgb = {x, 0, c};
  else
    rgb = {c, 0, x};
  const double m = v - c;
  return {rgb.r + m, rgb.g + m, rgb.b + m};
}

}  // namespace

Rgb object_colour(const Scene& scene, int index) {
  if (index < 0 || index >= static_cast<int>(scene.objects.size()))
    throw Error("object_colour: no object with index " + std::to_string(index));
  if (scene.objects[index].is_static) return hex(0xcdcdcd);
  int k = 0;
  for (int i = 0; i < index; ++i) k += scene.objects[i].is_static ? 0 : 1;
  if (k < static_cast<int>(kPalette.size())) return kPalette[k];
  // Beyond the palette: golden-angle hues, alternating in brightness.
  const int j = k - static_cast<int>(kPalette.size());
  return hsv(std::fmod(17 + 137.508 * j, 360.0), 0.55, j % 2 ? 0.70 : 0.88);
}

Rgb background_colour() {
  return hex(0xffffff);
}
Rgb hand_colour(HandRole role) {
  return role == HandRole::kActing ? hex(0xc2185b) : hex(0x1f5fae);
}
Rgb edge_colour(SupportLabel label) {
  switch (label) {
    case SupportLabel::kUnknown:
      return hex(0x1f4fd6);
    case SupportLabel::kUncertain:
      return hex(0xd7191c);
    case SupportLabel::kCertain:
      break;
  }
  return hex(0x111111);
}
Rgb mismatch_colour() {
  return hex(0xffa31a);
}
Rgb fell_colour() {
  return hex(0xe41a1c);
}

}  // namespace pileplan::grounding
