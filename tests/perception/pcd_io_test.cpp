// PCD v0.7 output of labelled clouds: header fields, ASCII and binary data, errors.
#include "pileplan/grounding/pcd_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "pileplan/error.h"

using namespace pileplan::grounding;

namespace {

LabelledCloud sample_cloud() {
  Scene s;
  Object b;
  b.id = "box";
  b.extents = {0.2, 0.2, 0.2};
  b.position = {0, 0, 0.1};
  s.objects.push_back(b);
  CameraIntrinsics k;
  k.width = 8;
  k.height = 6;
  k.fx = k.fy = 10;
  k.cx = 3.5;
  k.cy = 2.5;
  return render_depth(s, look_at({0.3, 0.1, 0.8}, {0, 0, 0.1}), k);
}

struct Parsed {
  std::map<std::string, std::string> header;
  std::vector<std::string> comments;
  std::string data;  // everything after the DATA line
};

Parsed parse(const std::string& doc) {
  Parsed p;
  std::size_t pos = 0;
  while (pos < doc.size()) {
    const std::size_t end = doc.find('\n', pos);
    const std::string line = doc.substr(pos, end - pos);
    pos = end + 1;
    if (line.starts_with("#")) {
      p.comments.push_back(line);
      continue;
    }
    const std::size_t sp = line.find(' ');
    p.header[line.substr(0, sp)] = line.substr(sp + 1);
    if (line.starts_with("DATA")) break;
  }
  p.data = doc.substr(pos);
  return p;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace

TEST(Pcd, AsciiHeaderAndPointsRoundTrip) {
  const LabelledCloud c = sample_cloud();
  ASSERT_GT(c.hit_count(), 0u);
  ASSERT_LT(c.hit_count(), c.points.size());
  const std::string path = ::testing::TempDir() + "cloud_ascii.pcd";
  write_pcd(c, path);
  const std::string doc = slurp(path);
  EXPECT_TRUE(doc.starts_with("# .PCD v0.7"));
  const Parsed p = parse(doc);
  EXPECT_EQ(p.header.at("VERSION"), "0.7");
  EXPECT_EQ(p.header.at("FIELDS"), "x y z label");
  EXPECT_EQ(p.header.at("SIZE"), "4 4 4 4");
  EXPECT_EQ(p.header.at("TYPE"), "F F F I");
  EXPECT_EQ(p.header.at("COUNT"), "1 1 1 1");
  EXPECT_EQ(p.header.at("WIDTH"), "8");
  EXPECT_EQ(p.header.at("HEIGHT"), "6");
  EXPECT_EQ(p.header.at("VIEWPOINT"), "0 0 0 1 0 0 0");
  EXPECT_EQ(p.header.at("POINTS"), "48");
  EXPECT_EQ(p.header.at("DATA"), "ascii");
  ASSERT_EQ(p.comments.size(), 2u);
  {  // the camera pose comment
    std::istringstream in(p.comments[1]);
    std::string hash, key;
    double tx, ty, tz, qw, qx, qy, qz;
    in >> hash >> key >> tx >> ty >> tz >> qw >> qx >> qy >> qz;
    EXPECT_EQ(key, "camera_in_world");
    EXPECT_TRUE(Eigen::Vector3d(tx, ty, tz).isApprox(c.camera_in_world.translation()));
    EXPECT_TRUE(Eigen::Quaterniond(qw, qx, qy, qz)
                    .toRotationMatrix()
                    .isApprox(c.camera_in_world.linear(), 1e-12));
  }
  std::istringstream data(p.data);
  std::string line;
  std::size_t i = 0;
  while (std::getline(data, line)) {
    ASSERT_LT(i, c.points.size());
    std::istringstream in(line);
    std::string xs, ys, zs;
    int label;
    in >> xs >> ys >> zs >> label;
    EXPECT_EQ(label, c.labels[i]);
    if (label < 0) {
      EXPECT_EQ(xs, "nan");
      EXPECT_EQ(zs, "nan");
    } else {
      EXPECT_EQ(std::stof(xs), c.points[i].x());  // shortest round-trip: exact
      EXPECT_EQ(std::stof(ys), c.points[i].y());
      EXPECT_EQ(std::stof(zs), c.points[i].z());
    }
    ++i;
  }
  EXPECT_EQ(i, c.points.size());
}

TEST(Pcd, BinaryDataIsPackedRecords) {
  const LabelledCloud c = sample_cloud();
  const std::string path = ::testing::TempDir() + "cloud_binary.pcd";
  write_pcd(c, path, true);
  const Parsed p = parse(slurp(path));
  EXPECT_EQ(p.header.at("DATA"), "binary");
  EXPECT_EQ(p.header.at("WIDTH"), "8");
  ASSERT_EQ(p.data.size(), 16u * c.points.size());
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    float xyz[3];
    std::int32_t label;
    std::memcpy(xyz, p.data.data() + 16 * i, 12);
    std::memcpy(&label, p.data.data() + 16 * i + 12, 4);
    EXPECT_EQ(label, c.labels[i]);
    if (label < 0)
      EXPECT_TRUE(std::isnan(xyz[0]) && std::isnan(xyz[1]) && std::isnan(xyz[2]));
    else
      EXPECT_EQ(Eigen::Vector3f(xyz[0], xyz[1], xyz[2]), c.points[i]);
  }
}

TEST(Pcd, UnwritablePathThrowsNamingTheFile) {
  const std::string path = ::testing::TempDir() + "no_such_dir/cloud.pcd";
  try {
    write_pcd(sample_cloud(), path);
    FAIL() << "no exception";
  } catch (const pileplan::Error& e) {
    EXPECT_EQ(e.where().file, path);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  LabelledCloud bad = sample_cloud();
  bad.labels.pop_back();
  EXPECT_THROW(pcd_document(bad), pileplan::Error);
}
