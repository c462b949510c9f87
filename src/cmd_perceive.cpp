// pileplan perceive: point cloud(s) to a scene. One PCD/PLY cloud in the camera frame, or a
// views file (JSON list of clouds with camera poses) that is registered and merged first.
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_util.h"
#include "commands.h"
#include "pileplan/error.h"
#include "pileplan/exit_codes.h"
#include "pileplan/grounding/perception.h"
#include "pileplan/grounding/perception_debug.h"

namespace pileplan::cli {

namespace {

bool is_views_file(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".json";
}

// Intrinsics of a Kinect-type sensor scaled to the cloud's image size (f = 525 px at 640 wide).
grounding::CameraIntrinsics intrinsics_for(const grounding::PointCloud& cloud) {
  grounding::CameraIntrinsics k;
  if (cloud.organised()) {
    const double scale = cloud.width / 640.0;
    k.width = cloud.width;
    k.height = cloud.height;
    k.fx = k.fy = 525 * scale;
    k.cx = (cloud.width - 1) / 2.0;
    k.cy = (cloud.height - 1) / 2.0;
  }
  return k;
}

std::string format_times(const std::vector<grounding::StageTime>& times) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(1);
  for (const grounding::StageTime& t : times)
    out << "  " << std::left << std::setw(14) << t.stage << std::right << std::setw(9)
        << t.seconds * 1e3 << " ms\n";
  return out.str();
}

void add_perception_options(CLI::App* sub, grounding::PerceptionParams& p) {
  const auto nonneg = CLI::NonNegativeNumber;
  const auto pos = CLI::PositiveNumber;
  // Table plane.
  sub->add_option("--table-distance", p.table.distance_threshold,
                  "table plane: RANSAC inlier distance [m]")
      ->check(pos)
      ->capture_default_str()
      ->group("Table plane");
  sub->add_option("--table-iterations", p.table.max_iterations, "table plane: RANSAC iterations")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str()
      ->group("Table plane");
  sub->add_option("--table-voxel", p.table.downsample_voxel,
                  "table plane: voxel size of the copy RANSAC runs on [m]; 0: full cloud")
      ->check(nonneg)
      ->capture_default_str()
      ->group("Table plane");
  sub->add_option("--table-max-tilt", p.table.max_tilt_deg,
                  "table plane: largest angle between its normal and up [deg]")
      ->check(CLI::Range(0.0, 90.0))
      ->capture_default_str()
      ->group("Table plane");
  sub->add_option("--table-planes", p.table.max_planes,
                  "table plane: planes tried, largest first, until one is horizontal-ish")
      ->check(CLI::Range(1, 100))
      ->capture_default_str()
      ->group("Table plane");
  sub->add_option("--table-min-fraction", p.table.min_inlier_fraction,
                  "table plane: smallest share of the points it must hold")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str()
      ->group("Table plane");
  sub->add_option("--table-thickness", p.table.thickness, "thickness of the table box [m]")
      ->check(pos)
      ->capture_default_str()
      ->group("Table plane");
  sub->add_option("--min-height", p.min_height, "points lower above the table count as table [m]")
      ->check(nonneg)
      ->capture_default_str()
      ->group("Table plane");
  sub->add_option("--max-height", p.max_height, "points higher above the table are ignored [m]")
      ->check(pos)
      ->capture_default_str()
      ->group("Table plane");
  sub->add_option("--attach-min-height", p.attach_min_height,
                  "points from here up to --min-height join the nearest segment [m]; "
                  ">= --min-height: off")
      ->check(nonneg)
      ->capture_default_str()
      ->group("Table plane");
  sub->add_option("--attach-radius", p.attach_radius,
                  "how near a segment point such a point must be [m]")
      ->check(pos)
      ->capture_default_str()
      ->group("Table plane");
  sub->add_option("--table-margin", p.table_margin,
                  "points farther outside the table's footprint are ignored [m]")
      ->check(nonneg)
      ->capture_default_str()
      ->group("Table plane");
  // Segmentation.
  const std::string seg = "Segmentation (supervoxels + LCCP)";
  sub->add_option("--voxel-resolution", p.segmentation.voxel_resolution,
                  "supervoxel voxel size [m]")
      ->check(pos)
      ->capture_default_str()
      ->group(seg);
  sub->add_option("--seed-resolution", p.segmentation.seed_resolution,
                  "supervoxel seed spacing [m]")
      ->check(pos)
      ->capture_default_str()
      ->group(seg);
  sub->add_option("--colour-importance", p.segmentation.colour_importance,
                  "supervoxel weight of colour")
      ->check(nonneg)
      ->capture_default_str()
      ->group(seg);
  sub->add_option("--spatial-importance", p.segmentation.spatial_importance,
                  "supervoxel weight of distance")
      ->check(nonneg)
      ->capture_default_str()
      ->group(seg);
  sub->add_option("--normal-importance", p.segmentation.normal_importance,
                  "supervoxel weight of normals")
      ->check(nonneg)
      ->capture_default_str()
      ->group(seg);
  sub->add_option("--concavity-tolerance", p.segmentation.concavity_tolerance_deg,
                  "LCCP: largest angle of a concave edge still merged [deg]")
      ->check(CLI::Range(0.0, 180.0))
      ->capture_default_str()
      ->group(seg);
  sub->add_option("--smoothness-threshold", p.segmentation.smoothness_threshold,
                  "LCCP: smoothness threshold")
      ->check(nonneg)
      ->capture_default_str()
      ->group(seg);
  sub->add_option("--k-factor", p.segmentation.k_factor, "LCCP: extended convexity (0 or 1)")
      ->check(CLI::Range(0u, 1u))
      ->capture_default_str()
      ->group(seg);
  sub->add_flag("!--no-sanity-criterion", p.segmentation.sanity_criterion,
                "LCCP: do not apply the sanity criterion")
      ->group(seg);
  sub->add_flag("!--no-camera-transform", p.segmentation.single_camera_transform,
                "supervoxels: do not use PCL's single-camera depth transform (always off for "
                "views files)")
      ->group(seg);
  sub->add_option("--min-supervoxels", p.segmentation.min_supervoxel_segment_size,
                  "LCCP: segments of fewer supervoxels merge into a neighbour")
      ->capture_default_str()
      ->group(seg);
  sub->add_option("--min-segment-points", p.segmentation.min_points,
                  "segments with fewer points are dropped")
      ->capture_default_str()
      ->group(seg);
  // Shape fitting.
  const std::string fit = "Shape fitting";
  sub->add_option("--fit-distance", p.fitting.distance_threshold,
                  "inlier distance of every model [m]")
      ->check(pos)
      ->capture_default_str()
      ->group(fit);
  sub->add_option("--fit-normal-weight", p.fitting.normal_distance_weight,
                  "weight of the normal angle in plane and cylinder RANSAC")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str()
      ->group(fit);
  sub->add_option("--normal-radius", p.fitting.normal_radius,
                  "neighbourhood of normal estimation [m]")
      ->check(pos)
      ->capture_default_str()
      ->group(fit);
  sub->add_option("--fit-iterations", p.fitting.max_iterations, "RANSAC iterations per model")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str()
      ->group(fit);
  sub->add_option("--perpendicular-tolerance", p.fitting.perpendicular_tolerance_deg,
                  "largest deviation from 90 deg between two faces of a box [deg]")
      ->check(CLI::Range(0.0, 45.0))
      ->capture_default_str()
      ->group(fit);
  sub->add_option("--min-face-fraction", p.fitting.min_face_fraction,
                  "a box's second face must hold this share of the segment")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str()
      ->group(fit);
  sub->add_option("--min-radius", p.fitting.min_radius, "smallest cylinder/sphere radius [m]")
      ->check(pos)
      ->capture_default_str()
      ->group(fit);
  sub->add_option("--max-radius", p.fitting.max_radius, "largest cylinder/sphere radius [m]")
      ->check(pos)
      ->capture_default_str()
      ->group(fit);
  sub->add_option("--accept-ratio", p.fitting.accept_ratio,
                  "a model explaining this share of a segment ends the search")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str()
      ->group(fit);
  sub->add_option("--min-extent", p.fitting.min_extent, "smallest box side / cylinder length [m]")
      ->check(pos)
      ->capture_default_str()
      ->group(fit);
  sub->add_option("--seed", p.fitting.seed, "seed of every RANSAC (table plane and fitting)")
      ->capture_default_str()
      ->group(fit);
  // Registration.
  const std::string reg = "Registration (views files)";
  sub->add_option("--registration", p.registration.method, "icp, gicp or none")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, grounding::RegistrationMethod>{
              {"icp", grounding::RegistrationMethod::kIcp},
              {"gicp", grounding::RegistrationMethod::kGicp},
              {"none", grounding::RegistrationMethod::kNone}},
          CLI::ignore_case))
      ->default_str("gicp")
      ->group(reg);
  sub->add_option("--registration-voxel", p.registration.voxel_size,
                  "voxel size of the copies that are aligned [m]")
      ->check(pos)
      ->capture_default_str()
      ->group(reg);
  sub->add_option("--max-correspondence", p.registration.max_correspondence_distance,
                  "largest correspondence distance [m]")
      ->check(pos)
      ->capture_default_str()
      ->group(reg);
  sub->add_option("--registration-iterations", p.registration.max_iterations,
                  "ICP/GICP iterations per view")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str()
      ->group(reg);
}

}  // namespace

void register_perceive(CLI::App& app, CommandTable& table) {
  struct Options {
    std::string input, output, debug_dir;
    bool times = false;
    grounding::PerceptionParams params;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "perceive",
      "Point cloud(s) to a scene: table plane, segmentation, box/cylinder/sphere fitting");
  sub->add_option("INPUT", o->input,
                  "a PCD or PLY cloud in the camera frame, or a views file (.json: a list of "
                  "{\"cloud\": FILE, \"pose\": {...}})")
      ->required();
  sub->add_option("-o,--output", o->output, "the scene file to write (default: stdout)");
  sub->add_option("--debug-dir", o->debug_dir,
                  "write segments.pcd (coloured segmentation) and a PNG per view here");
  sub->add_flag("--times", o->times, "print the time of every stage on stderr");
  add_perception_options(sub, o->params);
  table.add(sub, [o]() {
    grounding::PerceptionParams& p = o->params;
    p.table.seed = p.fitting.seed;
    // Errors of the pipeline (no table plane, ...) are about the input: name it.
    const auto named = [&](const auto& run) {
      try {
        run();
      } catch (const Error& e) {
        if (!e.where().file.empty()) throw;
        throw Error(SourceLocation{o->input, 0, 0, ""}, e.message());
      }
    };
    grounding::PerceptionResult r;
    std::vector<grounding::DebugView> debug_views;
    if (is_views_file(o->input)) {
      const std::vector<grounding::CameraView> views = grounding::load_views(o->input);
      std::cerr << o->input << ": " << views.size() << " views\n";
      named([&] {
        r = grounding::perceive(views, p,
                                [](const std::string& line) { std::cerr << line << "\n"; });
      });
      for (std::size_t i = 0; i < views.size(); ++i)
        debug_views.push_back(
            {"view_" + std::to_string(i), r.camera_poses[i], intrinsics_for(views[i].cloud)});
    } else {
      const grounding::PointCloud cloud = grounding::load_point_cloud(o->input);
      named([&] { r = grounding::perceive(cloud, p); });
      debug_views.push_back({"view_0", r.camera_poses[0], intrinsics_for(cloud)});
    }
    write_output(o->output, grounding::scene_to_json(r.scene));
    std::size_t fitted = 0;
    for (const grounding::PerceivedSegment& s : r.segments) {
      if (s.fitted) {
        ++fitted;
      } else {
        std::cerr << "perceive: a segment of " << s.segment.indices.size()
                  << " points was left out: " << s.reason << "\n";
      }
    }
    if (!o->output.empty() && o->output != "-")
      std::cerr << o->output << ": " << fitted << " objects from " << r.segments.size()
                << " segments, plus the table\n";
    if (!o->debug_dir.empty())
      for (const std::string& f : grounding::write_perception_debug(r, debug_views, o->debug_dir))
        std::cerr << "wrote " << f << "\n";
    if (o->times) std::cerr << "stage times:\n" << format_times(r.times);
    return kExitOk;
  });
}

}  // namespace pileplan::cli
