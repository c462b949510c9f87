// Point cloud loading (PCD ascii/binary/binary_compressed, PLY) and saving, and the diagnostics
// for malformed files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "../common/test_paths.h"
#include "pileplan/error.h"
#include "pileplan/grounding/point_cloud.h"

using namespace pileplan::grounding;
using pileplan::test::data_path;
using pileplan::test::source_path;

namespace {

class PointCloudIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("pileplan_pc_io_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& bytes) const {
    const std::string path = (dir_ / name).string();
    std::ofstream f(path, std::ios::binary);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return path;
  }

  // The diagnostic of loading `path`; fails the test when it loads.
  static std::string error_of(const std::string& path) {
    try {
      (void)load_point_cloud(path);
    } catch (const pileplan::Error& e) {
      EXPECT_EQ(e.where().file, path);
      return e.what();
    }
    ADD_FAILURE() << path << " loaded";
    return {};
  }

  std::filesystem::path dir_;
};

template <typename T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

const char* kXyzHeader =
    "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";

TEST_F(PointCloudIo, LoadsMosdOrganisedCompressedCloudWithLabelsAndColours) {
  const PointCloud c = load_point_cloud(data_path("pointclouds/mosd/learn17.pcd"));
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_TRUE(c.organised());
  ASSERT_EQ(c.size(), 640u * 480u);
  ASSERT_EQ(c.colours.size(), c.size());
  ASSERT_EQ(c.labels.size(), c.size());
  // A Kinect frame: most pixels valid, some (shadows, far range) NaN and kept in place.
  const std::size_t finite = c.finite_count();
  EXPECT_GT(finite, c.size() / 2);
  EXPECT_LT(finite, c.size());
  std::size_t object_points = 0, coloured = 0;
  float zmin = 1e9f, zmax = -1e9f;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (!c.points[i].allFinite()) {
      EXPECT_TRUE(std::isnan(c.points[i].x()));
      continue;
    }
    zmin = std::min(zmin, c.points[i].z());
    zmax = std::max(zmax, c.points[i].z());
    if (c.labels[i] >= 20) ++object_points;  // objects are labelled 10k.. for k >= 2
    if (c.colours[i][0] || c.colours[i][1] || c.colours[i][2]) ++coloured;
  }
  EXPECT_GT(object_points, 1000u);
  EXPECT_GT(coloured, finite / 2);
  // The camera is about a metre from the table (README of the data).
  EXPECT_GT(zmin, 0.3f);
  EXPECT_LT(zmax, 3.0f);
}

TEST_F(PointCloudIo, LoadsPairwiseXyzCapture) {
  const PointCloud c = load_point_cloud(data_path("pointclouds/pairwise/capture0001.pcd"));
  EXPECT_EQ(c.width * c.height, static_cast<int>(c.size()));
  EXPECT_FALSE(c.has_colours());
  EXPECT_FALSE(c.has_labels());
  EXPECT_GT(c.finite_count(), 100000u);
}

TEST_F(PointCloudIo, AsciiUnorganisedDropsNonFinitePoints) {
  const std::string path = write("a.pcd", std::string(kXyzHeader) +
                                              "WIDTH 4\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
                                              "POINTS 4\nDATA ascii\n"
                                              "1 2 3\nnan nan nan\n4 5 6\n7 inf 8\n");
  const PointCloud c = load_point_cloud(path);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.width, 2);
  EXPECT_EQ(c.height, 1);
  EXPECT_EQ(c.points[0], Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(c.points[1], Eigen::Vector3f(4, 5, 6));
}

TEST_F(PointCloudIo, OrganisedKeepsNanPixelsInPlace) {
  const std::string path = write(
      "o.pcd", std::string(kXyzHeader) +
                   "WIDTH 2\nHEIGHT 2\nPOINTS 4\nDATA ascii\n1 1 1\nnan nan nan\n2 2 2\n3 3 3\n");
  const PointCloud c = load_point_cloud(path);
  ASSERT_EQ(c.size(), 4u);
  EXPECT_TRUE(c.organised());
  EXPECT_EQ(c.finite_count(), 3u);
  EXPECT_TRUE(std::isnan(c.points[1].x()));  // u = 1, v = 0
  EXPECT_EQ(c.points[2], Eigen::Vector3f(2, 2, 2));
}

TEST_F(PointCloudIo, RenderStyleSignedLabelMinusOneIsNoHit) {
  // `pileplan render` writes label TYPE I, -1 where the ray hit nothing, after a comment line.
  const std::string header =
      "# .PCD v0.7 - Point Cloud Data file format\n# camera_in_world 0 0 1 1 0 0 0\n"
      "VERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F I\nCOUNT 1 1 1 1\n"
      "WIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\n";
  const PointCloud a =
      load_point_cloud(write("l.pcd", header + "DATA ascii\n0 0 1 2\n0 1 1 -1\n1 0 1 0\n"));
  ASSERT_EQ(a.labels.size(), 3u);
  EXPECT_EQ(a.labels[0], 2u);
  EXPECT_EQ(a.labels[1], 0xFFFFFFFFu);
  EXPECT_EQ(a.labels[2], 0u);

  std::string bin = header + "DATA binary\n";
  for (int i = 0; i < 3; ++i) {
    put(bin, 0.5f * static_cast<float>(i));
    put(bin, 0.0f);
    put(bin, 1.0f);
    put(bin, std::int32_t{i - 1});
  }
  const PointCloud b = load_point_cloud(write("l_bin.pcd", bin));
  ASSERT_EQ(b.labels.size(), 3u);
  EXPECT_EQ(b.labels[0], 0xFFFFFFFFu);
  EXPECT_EQ(b.labels[2], 1u);
  EXPECT_FLOAT_EQ(b.points[2].x(), 1.0f);
}

TEST_F(PointCloudIo, BinaryWithPackedRgbAndPadding) {
  // PCL pads binary points with '_' fields; rgb packed as a float as PCL's PointXYZRGB does.
  std::string bin =
      "VERSION 0.7\nFIELDS x y z _ rgb\nSIZE 4 4 4 1 4\nTYPE F F F U F\nCOUNT 1 1 1 4 1\n"
      "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n";
  for (int i = 0; i < 2; ++i) {
    put(bin, 1.0f + static_cast<float>(i));
    put(bin, 2.0f);
    put(bin, 3.0f);
    put(bin, std::uint32_t{0});
    const std::uint32_t packed = (10u + static_cast<std::uint32_t>(i)) << 16 | 20u << 8 | 30u;
    float f = 0;
    std::memcpy(&f, &packed, 4);
    put(bin, f);
  }
  const PointCloud c = load_point_cloud(write("rgb.pcd", bin));
  ASSERT_EQ(c.size(), 2u);
  ASSERT_TRUE(c.has_colours());
  EXPECT_EQ(c.colours[1], (std::array<std::uint8_t, 3>{11, 20, 30}));
  EXPECT_EQ(c.points[1], Eigen::Vector3f(2, 2, 3));
}

// PCL's own header parser reads on after DATA and would take this binary data for a POINTS
// line; found by fuzzing (a saved cloud whose floats began with "\nSIZE").
TEST_F(PointCloudIo, BinaryDataThatLooksLikeAHeaderLine) {
  const std::string path =
      write("hdr.pcd", std::string(kXyzHeader) +
                           "WIDTH 2\nPOINTS 2\nDATA binary\nPOINTS 9999\n\nSIZE 4 4 4\n");
  const PointCloud c = load_point_cloud(path);
  ASSERT_EQ(c.size(), 2u);
  float x = 0;
  std::memcpy(&x, "POIN", 4);
  EXPECT_EQ(c.points[0].x(), x);
  EXPECT_TRUE(c.points[1].allFinite());
}

TEST_F(PointCloudIo, TinyBinaryCompressedFile) {
  const PointCloud c = load_point_cloud(source_path("tests/perception/data/tiny_compressed.pcd"));
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c.points[0], Eigen::Vector3f(0, 0, 1));
  EXPECT_EQ(c.points[2], Eigen::Vector3f(0, 0.5f, 1));
  ASSERT_TRUE(c.has_labels());
  EXPECT_EQ(c.labels[1], 7u);
}

TEST_F(PointCloudIo, SaveAndLoadRoundTripOrganised) {
  PointCloud c;
  c.width = 3;
  c.height = 2;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int i = 0; i < 6; ++i) {
    c.points.emplace_back(0.1f * static_cast<float>(i), -0.2f, 1.5f);
    c.colours.push_back({static_cast<std::uint8_t>(i * 40), 7, 255});
    c.labels.push_back(i == 4 ? 0xFFFFFFFFu : static_cast<std::uint32_t>(i));
  }
  c.points[3] = Eigen::Vector3f(nan, nan, nan);
  const std::string path = (dir_ / "round.pcd").string();
  save_point_cloud(c, path);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  std::ifstream f(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("FIELDS x y z rgb label"), std::string::npos);
  EXPECT_NE(text.find("DATA binary\n"), std::string::npos);

  const PointCloud d = load_point_cloud(path);
  EXPECT_EQ(d.width, 3);
  EXPECT_EQ(d.height, 2);
  ASSERT_EQ(d.size(), 6u);
  EXPECT_EQ(d.finite_count(), 5u);
  EXPECT_TRUE(std::isnan(d.points[3].z()));
  for (std::size_t i = 0; i < 6; ++i) {
    if (i != 3) {
      EXPECT_EQ(d.points[i], c.points[i]) << i;
    }
    EXPECT_EQ(d.colours[i], c.colours[i]) << i;
    EXPECT_EQ(d.labels[i], c.labels[i]) << i;
  }
}

TEST_F(PointCloudIo, SaveUnorganisedXyzOnlyAndRejectsBadShape) {
  PointCloud c;
  c.points = {{1, 2, 3}, {4, 5, 6}};
  c.width = 2;
  const std::string path = (dir_ / "xyz.pcd").string();
  save_point_cloud(c, path);
  const PointCloud d = load_point_cloud(path);
  EXPECT_EQ(d.size(), 2u);
  EXPECT_FALSE(d.has_colours());
  EXPECT_FALSE(d.has_labels());
  EXPECT_EQ(d.points[1], Eigen::Vector3f(4, 5, 6));

  c.width = 3;  // 3 x 1 != 2 points
  EXPECT_THROW(save_point_cloud(c, path), pileplan::Error);
  EXPECT_THROW(save_point_cloud(PointCloud{}, path), pileplan::Error);
}

TEST_F(PointCloudIo, PlyAsciiWithColoursAndLabel) {
  const std::string path = write("a.ply",
                                 "ply\nformat ascii 1.0\ncomment made by hand\n"
                                 "element vertex 3\nproperty float x\nproperty float y\n"
                                 "property float z\nproperty uchar red\nproperty uchar green\n"
                                 "property uchar blue\nproperty int label\n"
                                 "element face 1\nproperty list uchar int vertex_indices\n"
                                 "end_header\n"
                                 "0 0 1 255 0 0 3\n1 0 1 0 255 0 -1\nnan 0 1 0 0 255 5\n"
                                 "3 0 1 2\n");
  const PointCloud c = load_point_cloud(path);
  ASSERT_EQ(c.size(), 2u);  // the NaN vertex is dropped
  ASSERT_TRUE(c.has_colours());
  ASSERT_TRUE(c.has_labels());
  EXPECT_EQ(c.colours[0], (std::array<std::uint8_t, 3>{255, 0, 0}));
  EXPECT_EQ(c.colours[1], (std::array<std::uint8_t, 3>{0, 255, 0}));
  EXPECT_EQ(c.labels[1], 0xFFFFFFFFu);
  EXPECT_EQ(c.points[1], Eigen::Vector3f(1, 0, 1));
}

TEST_F(PointCloudIo, PlyBinaryLittleAndBigEndian) {
  const std::string head =
      "element vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
      "property double confidence\nend_header\n";
  std::string le = "ply\nformat binary_little_endian 1.0\n" + head;
  std::string be = "ply\nformat binary_big_endian 1.0\n" + head;
  for (int i = 0; i < 2; ++i) {
    const float v[3] = {1.0f * static_cast<float>(i), 2.0f, -3.5f};
    for (float f : v) {
      put(le, f);
      std::uint32_t u = 0;
      std::memcpy(&u, &f, 4);
      put(be, __builtin_bswap32(u));
    }
    put(le, 0.5);
    std::uint64_t d = 0;
    const double half = 0.5;
    std::memcpy(&d, &half, 8);
    put(be, __builtin_bswap64(d));
  }
  for (const auto& [name, bytes] : {std::pair{"le.ply", le}, std::pair{"be.ply", be}}) {
    const PointCloud c = load_point_cloud(write(name, bytes));
    ASSERT_EQ(c.size(), 2u) << name;
    EXPECT_EQ(c.points[1], Eigen::Vector3f(1, 2, -3.5f)) << name;
  }
}

TEST_F(PointCloudIo, MissingFileIsNamed) {
  const std::string path = (dir_ / "nope.pcd").string();
  const std::string msg = error_of(path);
  EXPECT_NE(msg.find(path + ": error: cannot open file"), std::string::npos) << msg;
  EXPECT_NE(error_of(dir_.string()).find("not a regular file"), std::string::npos);
}

// Malformed PCD files: each diagnostic names the file and the header line.
TEST_F(PointCloudIo, MalformedPcdHeadersNameFileAndLine) {
  struct Case {
    const char* name;
    std::string text;
    const char* where;  // "LINE: error: FRAGMENT"
  };
  const std::string xyz = kXyzHeader;  // lines 1-6
  const Case cases[] = {
      {"empty", "", "1: error: empty file"},
      {"no_data", xyz + "WIDTH 1\nHEIGHT 1\nPOINTS 1\n", "10: error: the header has no DATA line"},
      {"no_xyz", "FIELDS a b\nSIZE 4 4\nTYPE F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2\n",
       "1: error: the cloud has no x y z fields"},
      {"empty_cloud", xyz + "WIDTH 0\nHEIGHT 1\nPOINTS 0\nDATA ascii\n",
       "9: error: empty cloud (POINTS 0)"},
      {"shape", xyz + "WIDTH 3\nHEIGHT 2\nPOINTS 5\nDATA ascii\n", "9: error: WIDTH x HEIGHT"},
      {"huge", xyz + "WIDTH 4000000000\nHEIGHT 4000000000\nPOINTS 4000000000\nDATA binary\n",
       "9: error: WIDTH x HEIGHT"},
      {"huge_points", xyz + "WIDTH 100000000\nHEIGHT 1\nPOINTS 100000000\nDATA binary\n\n",
       "9: error: cloud data larger than 1 GiB"},
      {"size_count", "FIELDS x y z\nSIZE 4 4\nTYPE F F F\n", "2: error: SIZE has 2 values for 3"},
      {"bad_type", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F Q\n", "3: error: TYPE 'Q' is not F, U or I"},
      {"int_x", "FIELDS x y z\nSIZE 4 4 4\nTYPE I F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
       "1: error: field x must be a float"},
      {"unknown", xyz + "DEPTH 3\n", "7: error: unknown header line 'DEPTH'"},
      {"twice", xyz + "WIDTH 1\nWIDTH 1\n", "8: error: WIDTH given twice"},
      {"data_kind", xyz + "WIDTH 1\nPOINTS 1\nDATA zip\n", "9: error: DATA must be ascii"},
      {"short_ascii", xyz + "WIDTH 3\nPOINTS 3\nDATA ascii\n1.000 2.000 3.000\n4.000 5.000 6.000\n",
       "12: error: the data ends after 2 of 3 points"},
      {"word", xyz + "WIDTH 2\nPOINTS 2\nDATA ascii\n1 2 3\n4 five 6\n",
       "11: error: value 'five' of field y"},
      {"short_section", xyz + "WIDTH 3\nPOINTS 3\nDATA ascii\n1 2 3\n4 5 6\n",
       "9: error: the data section (12 bytes) is too short for 3 points"},
      {"columns", xyz + "WIDTH 1\nPOINTS 1\nDATA ascii\n1.5 2.5\n",
       "10: error: point 1 has 2 values"},
      {"extra", xyz + "WIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n4 5 6\n",
       "11: error: more data than the 1 points"},
      {"all_nan", xyz + "WIDTH 1\nPOINTS 1\nDATA ascii\nnan nan nan\n",
       " error: the cloud has no finite point"},
      {"short_binary", xyz + "WIDTH 2\nPOINTS 2\nDATA binary\n0123456789",
       "9: error: the binary data has 10 bytes, the header needs 24"},
      {"blank_line", xyz + "WIDTH 1\n \nPOINTS 1\nDATA ascii\n1 2 3\n",
       "8: error: blank line of spaces"},
      {"nul", xyz + std::string("WID\0TH 1\n", 9), "7: error: control character in the header"},
      {"label_float",
       "FIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3 4\n",
       "1: error: field label must be an integer"},
  };
  for (const Case& c : cases) {
    const std::string path = write(std::string(c.name) + ".pcd", c.text);
    const std::string msg = error_of(path);
    EXPECT_NE(msg.find(path + ":" + c.where), std::string::npos) << c.name << ": " << msg;
  }
}

TEST_F(PointCloudIo, MalformedBinaryCompressedSizes) {
  const std::string head = std::string(kXyzHeader) + "WIDTH 2\nPOINTS 2\nDATA binary_compressed\n";
  auto sizes = [&](std::uint32_t comp, std::uint32_t uncomp, std::size_t payload) {
    std::string s = head;
    put(s, comp);
    put(s, uncomp);
    s += std::string(payload, '\x01');
    return s;
  };
  const struct {
    const char* name;
    std::string text;
    const char* fragment;
  } cases[] = {
      {"no_sizes", head + "abc", "9: error: binary_compressed data without its sizes"},
      {"comp_too_big", sizes(1000, 24, 10), "9: error: compressed size 1000 does not fit"},
      {"comp_zero", sizes(0, 24, 10), "9: error: compressed size 0"},
      {"uncomp_wrong", sizes(10, 4000000, 10), "9: error: uncompressed size 4000000 is not"},
      {"garbage_lzf", sizes(10, 24, 10), "9: error: PCL's PCD reader rejected the data"},
  };
  for (const auto& c : cases) {
    const std::string path = write(std::string(c.name) + ".pcd", c.text);
    const std::string msg = error_of(path);
    EXPECT_NE(msg.find(path + ":" + c.fragment), std::string::npos) << c.name << ": " << msg;
  }
}

TEST_F(PointCloudIo, MalformedPlyHeadersNameFileAndLine) {
  const std::string vtx =
      "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n";
  const struct {
    const char* name;
    std::string text;
    const char* fragment;
  } cases[] = {
      {"magic", "plx\nformat ascii 1.0\n", "1: error: not a PLY file"},
      {"no_format", "ply\n" + vtx + "end_header\n1 2 3\n", "6: error: the header has no format"},
      {"no_end", "ply\nformat ascii 1.0\n" + vtx, "7: error: the header has no end_header"},
      {"no_vertex", "ply\nformat ascii 1.0\nelement face 1\nproperty uchar a\nend_header\n1\n",
       "5: error: the file has no vertex element"},
      {"count", "ply\nformat ascii 1.0\nelement vertex -1\n", "3: error: element must be"},
      {"huge",
       "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\n"
       "property float x\nproperty float y\nproperty float z\nend_header\n",
       "3: error: more vertices than pileplan reads"},
      {"short", "ply\nformat binary_little_endian 1.0\n" + vtx + "end_header\n12345678",
       "3: error: the binary data is too short for 1 vertex"},
      {"alpha", "ply\nformat ascii 1.0\n" + vtx + "property uchar alpha\nend_header\n1 2 3 4\n",
       "3: error: vertex alpha must follow red green blue"},
      {"colour_order",
       "ply\nformat ascii 1.0\n" + vtx +
           "property uchar blue\nproperty uchar red\nproperty uchar green\n"
           "end_header\n",
       "3: error: vertex colours must be the properties red green blue"},
      {"vertex_list", "ply\nformat ascii 1.0\n" + vtx + "property list uchar float n\nend_header\n",
       "3: error: list property 'n' of vertex is not supported"},
      {"obj_info",
       "ply\nformat ascii 1.0\nobj_info num_cols 5\nobj_info num_rows 5\n" + vtx +
           "end_header\n1 2 3\n",
       "5: error: obj_info num_cols x num_rows = 5 x 5 is not the vertex count 1"},
      {"range_grid", "ply\nformat ascii 1.0\n" + vtx + "element range_grid 1\n",
       "7: error: range_grid"},
      {"word", "ply\nformat ascii 1.0\n" + vtx + "end_header\n1 two 3\n",
       "8: error: element vertex 0: bad or missing value of y"},
      {"extra", "ply\nformat ascii 1.0\n" + vtx + "end_header\n1 2 3\n4 5 6\n",
       "9: error: data after the last element"},
      {"all_nan", "ply\nformat ascii 1.0\n" + vtx + "end_header\nnan nan nan\n",
       " error: the cloud has no finite point"},
  };
  for (const auto& c : cases) {
    const std::string path = write(std::string(c.name) + ".ply", c.text);
    const std::string msg = error_of(path);
    EXPECT_NE(msg.find(path + ":" + c.fragment), std::string::npos) << c.name << ": " << msg;
  }
}

}  // namespace
