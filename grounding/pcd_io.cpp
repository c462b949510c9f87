#include "pileplan/grounding/pcd_io.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "pileplan/error.h"

namespace pileplan::grounding {

namespace {

void append_float(std::string& out, float f) {
  if (std::isnan(f)) {
    out += "nan";
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, f);  // shortest round-trip form
  out.append(buf, r.ptr);
}

}  // namespace

std::string pcd_document(const LabelledCloud& cloud, bool binary) {
  const std::size_t n = static_cast<std::size_t>(cloud.width) * cloud.height;
  if (cloud.width <= 0 || cloud.height <= 0 || cloud.points.size() != n || cloud.labels.size() != n)
    throw Error("write_pcd: cloud size does not match width x height");
  const Eigen::Vector3d t = cloud.camera_in_world.translation();
  const Eigen::Quaterniond q(cloud.camera_in_world.linear());
  std::ostringstream head;
  head.precision(17);
  head << "# .PCD v0.7 - Point Cloud Data file format\n"
       << "# camera_in_world " << t.x() << " " << t.y() << " " << t.z() << " " << q.w() << " "
       << q.x() << " " << q.y() << " " << q.z() << "\n"
       << "VERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F I\nCOUNT 1 1 1 1\n"
       << "WIDTH " << cloud.width << "\nHEIGHT " << cloud.height << "\n"
       << "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n << "\nDATA " << (binary ? "binary" : "ascii")
       << "\n";
  std::string out = head.str();
  if (binary) {
    static_assert(sizeof(float) == 4);
    out.reserve(out.size() + 16 * n);
    for (std::size_t i = 0; i < n; ++i) {
      char rec[16];
      const float xyz[3] = {cloud.points[i].x(), cloud.points[i].y(), cloud.points[i].z()};
      const std::int32_t label = cloud.labels[i];
      std::memcpy(rec, xyz, 12);  // the hosts we build for are little-endian, as PCD binary is
      std::memcpy(rec + 12, &label, 4);
      out.append(rec, 16);
    }
  } else {
    out.reserve(out.size() + 24 * n);
    for (std::size_t i = 0; i < n; ++i) {
      append_float(out, cloud.points[i].x());
      out += ' ';
      append_float(out, cloud.points[i].y());
      out += ' ';
      append_float(out, cloud.points[i].z());
      out += ' ';
      out += std::to_string(cloud.labels[i]);
      out += '\n';
    }
  }
  return out;
}

void write_pcd(const LabelledCloud& cloud, const std::string& path, bool binary) {
  const std::string doc = pcd_document(cloud, binary);
  const SourceLocation where{path, 0, 0, ""};
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw Error(where, "cannot open file for writing");
    f.write(doc.data(), static_cast<std::streamsize>(doc.size()));
    f.flush();
    if (!f) {
      std::remove(tmp.c_str());
      throw Error(where, "cannot write file");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw Error(where, "cannot rename the temporary file into place");
  }
}

}  // namespace pileplan::grounding
