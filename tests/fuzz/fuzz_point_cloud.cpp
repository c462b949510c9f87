// Fuzz target: load_point_cloud on PCD and PLY files (PCL reads files, so the input is written
// to a temporary file first), and a save/load round trip of what loads.
//
// Input: one byte choosing the extension (even: .pcd, odd: .ply), then the file's bytes.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "pileplan/error.h"
#include "pileplan/grounding/point_cloud.h"

namespace {

std::string temp_path(const char* ext) {
  // One file per process and extension: libFuzzer runs inputs one after another.
  return (std::filesystem::temp_directory_path() /
          ("pileplan_fuzz_cloud_" + std::to_string(::getpid()) + ext))
      .string();
}

bool same_point(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  if (!a.allFinite() || !b.allFinite()) return !a.allFinite() && !b.allFinite();
  return a == b;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pileplan::grounding;
  if (size == 0) return 0;
  const std::string path = temp_path((data[0] & 1) ? ".ply" : ".pcd");
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  PointCloud cloud;
  bool loaded = false;
  try {
    cloud = load_point_cloud(path);
    loaded = true;
  } catch (const pileplan::Error& e) {
    // Rejected input; PILEPLAN_FUZZ_VERBOSE=1 prints why (to check what the seeds reach).
    if (std::getenv("PILEPLAN_FUZZ_VERBOSE")) std::fprintf(stderr, "%s\n", e.what());
  }
  std::remove(path.c_str());
  if (!loaded) return 0;

  // What loads must be consistent and survive save + load unchanged.
  const std::size_t n = cloud.size();
  if (n == 0 || cloud.finite_count() == 0 ||
      static_cast<std::size_t>(cloud.width) * static_cast<std::size_t>(cloud.height) != n ||
      (cloud.has_colours() && cloud.colours.size() != n) ||
      (cloud.has_labels() && cloud.labels.size() != n) ||
      (!cloud.organised() && cloud.finite_count() != n))
    __builtin_trap();
  const std::string saved = temp_path("_saved.pcd");
  try {
    save_point_cloud(cloud, saved);
    const PointCloud back = load_point_cloud(saved);
    if (back.width != cloud.width || back.height != cloud.height || back.size() != n ||
        back.colours != cloud.colours || back.labels != cloud.labels)
      __builtin_trap();
    for (std::size_t i = 0; i < n; ++i)
      if (!same_point(back.points[i], cloud.points[i])) __builtin_trap();
  } catch (const pileplan::Error& e) {
    std::fprintf(stderr, "round trip failed: %s\n", e.what());
    __builtin_trap();  // a cloud we loaded must save and load again
  }
  std::remove(saved.c_str());
  return 0;
}
