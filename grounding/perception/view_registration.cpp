// Views files, ICP/GICP refinement of camera poses, and merging of registered views.
// GCC 12 reports -Warray-bounds falsely for Eigen's packet loads of 3-vectors inside PCL's ICP
// (TransformationEstimationSVD, Eigen::umeyama); the location it blames is in xmmintrin.h, so
// the pragma must come before the first include.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Warray-bounds"
#endif
#include "pileplan/grounding/view_registration.h"

#include <pcl/filters/voxel_grid.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <sstream>

#include "../json_util.h"
#include "pileplan/error.h"

namespace pileplan::grounding {

using nlohmann::json;

std::vector<CameraView> load_views(const std::string& views_json_path) {
  const JsonReader r{views_json_path};
  const json doc = r.parse(read_text_file(views_json_path));
  if (!doc.is_array()) r.fail("(document)", "must be a JSON list of views");
  if (doc.empty()) r.fail("(document)", "the list of views is empty");
  const std::filesystem::path folder = std::filesystem::path(views_json_path).parent_path();
  std::vector<CameraView> views;
  for (std::size_t i = 0; i < doc.size(); ++i) {
    const std::string field = "[" + std::to_string(i) + "]";
    const json& v = doc[i];
    r.require_object(v, field);
    r.allow_keys(v, field, {"cloud", "pose"});
    CameraView view;
    view.cloud_file = r.string(r.at(v, "cloud", field), field + ".cloud");
    if (view.cloud_file.empty()) r.fail(field + ".cloud", "must not be empty");
    const json& pose = r.at(v, "pose", field);
    const std::string pf = field + ".pose";
    r.require_object(pose, pf);
    r.allow_keys(pose, pf, {"position", "orientation"});
    const Eigen::Vector3d position = r.vector3(r.at(pose, "position", pf), pf + ".position");
    const Eigen::Quaterniond q =
        r.quaternion(r.at(pose, "orientation", pf), pf + ".orientation");  // normalised
    view.pose = Eigen::Isometry3d::Identity();
    view.pose.linear() = q.toRotationMatrix();
    view.pose.translation() = position;

    std::filesystem::path file(view.cloud_file);
    if (file.is_relative()) file = folder / file;
    try {
      view.cloud = load_point_cloud(file.string());
    } catch (const Error& e) {
      // Keep the cloud's own location (file:line) and say which view needed it.
      throw Error(e.where(),
                  e.message() + " (the cloud of " + field + " in " + views_json_path + ")");
    }
    views.push_back(std::move(view));
  }
  return views;
}

const char* to_string(RegistrationMethod m) {
  switch (m) {
    case RegistrationMethod::kNone:
      return "none";
    case RegistrationMethod::kIcp:
      return "icp";
    case RegistrationMethod::kGicp:
      return "gicp";
  }
  return "?";
}

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// The finite points of a view, in the frame given by `pose`.
Cloud::Ptr finite_points(const PointCloud& c, const Eigen::Isometry3d& pose) {
  auto out = std::make_shared<Cloud>();
  out->reserve(c.points.size());
  for (const Eigen::Vector3f& p : c.points) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3f w = (pose * p.cast<double>()).cast<float>();
    out->push_back(pcl::PointXYZ(w.x(), w.y(), w.z()));
  }
  out->width = static_cast<std::uint32_t>(out->size());
  out->height = 1;
  out->is_dense = true;
  return out;
}

// The coarse pass's correspondence distance, as a multiple of the final one.
constexpr double kCoarseFactor = 2.0;

Cloud::Ptr downsample(const Cloud::Ptr& in, double leaf) {
  if (!(leaf > 0) || in->empty()) return in;
  auto out = std::make_shared<Cloud>();
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(in);
  const auto l = static_cast<float>(leaf);
  grid.setLeafSize(l, l, l);
  grid.filter(*out);
  return out;
}

// Registration::getFitnessScore's measure: the mean squared distance from each source point to
// its nearest target point, over the pairs within `max_distance`.
double fitness_of(const Cloud& source, const pcl::KdTreeFLANN<pcl::PointXYZ>& target_tree,
                  double max_distance) {
  const double max_sq = max_distance * max_distance;
  double sum = 0;
  std::size_t n = 0;
  pcl::Indices idx(1);
  std::vector<float> sq(1);
  for (const pcl::PointXYZ& p : source) {
    if (target_tree.nearestKSearch(p, 1, idx, sq) == 1 && sq[0] <= max_sq) {
      sum += sq[0];
      ++n;
    }
  }
  return n == 0 ? std::numeric_limits<double>::max() : sum / static_cast<double>(n);
}

}  // namespace

RegistrationResult register_views(const std::vector<CameraView>& views,
                                  const RegistrationParams& params,
                                  const std::function<void(const std::string&)>& progress) {
  RegistrationResult result;
  if (views.empty()) return result;
  result.poses.push_back(views[0].pose);
  result.fitness.push_back(0.0);
  result.converged.push_back(true);
  if (progress) progress("view 0 (" + views[0].cloud_file + "): anchors the world frame");

  // The union of the registered views so far, in the world frame, downsampled again after each
  // addition so that overlapping views do not pile up points.
  Cloud::Ptr target = downsample(finite_points(views[0].cloud, views[0].pose), params.voxel_size);
  // GICP estimates each point's covariance from its 20 nearest neighbours.
  const std::size_t min_points = params.method == RegistrationMethod::kGicp ? 20 : 3;

  for (std::size_t i = 1; i < views.size(); ++i) {
    const CameraView& v = views[i];
    // The view placed at its given pose; registration then finds a correction near identity
    // (rather than passing the pose as the guess, which GICP handled less well in our tests).
    const Cloud::Ptr source = downsample(finite_points(v.cloud, v.pose), params.voxel_size);
    Eigen::Isometry3d pose = v.pose;
    double fitness = std::numeric_limits<double>::max();
    bool converged = true;
    bool scored = false;
    std::string how = "kept its given pose";

    const bool enough = source->size() >= min_points && target->size() >= min_points;
    if (params.method != RegistrationMethod::kNone && enough) {
      std::unique_ptr<pcl::Registration<pcl::PointXYZ, pcl::PointXYZ>> reg;
      if (params.method == RegistrationMethod::kIcp)
        reg = std::make_unique<pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>>();
      else
        reg =
            std::make_unique<pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>>();
      reg->setInputSource(source);
      reg->setInputTarget(target);
      reg->setMaximumIterations(params.max_iterations);
      reg->setTransformationEpsilon(params.transformation_epsilon);
      reg->setEuclideanFitnessEpsilon(params.euclidean_fitness_epsilon);
      Cloud aligned;
      // Coarse to fine: a pass with twice the correspondence distance first catches pose errors
      // that move far points by more than the distance (5 degrees at 3 m: 26 cm; with 0.10 m
      // alone GICP did not recover such an error in our tests).
      reg->setMaxCorrespondenceDistance(kCoarseFactor * params.max_correspondence_distance);
      reg->align(aligned);
      const Eigen::Matrix4f coarse =
          reg->hasConverged() ? reg->getFinalTransformation() : Eigen::Matrix4f::Identity();
      reg->setMaxCorrespondenceDistance(params.max_correspondence_distance);
      reg->align(aligned, coarse);
      converged = reg->hasConverged();
      if (converged) {
        pose = Eigen::Isometry3d(reg->getFinalTransformation().cast<double>()) * v.pose;
        // Re-orthonormalise: the float product drifts from a rotation by ~1e-7.
        pose.linear() = Eigen::Quaterniond(pose.linear()).normalized().toRotationMatrix();
        how = std::string(to_string(params.method)) + " converged";
        // getFitnessScore compares squared distances with its bound.
        const double d = params.max_correspondence_distance;
        fitness = reg->getFitnessScore(d * d);
        scored = true;
      } else {
        how = std::string(to_string(params.method)) + " did not converge, kept its given pose";
      }
    } else if (params.method != RegistrationMethod::kNone) {
      converged = false;
      how = "too few points to register (" + std::to_string(source->size()) +
            "), kept its given pose";
    }
    // Otherwise the same measure at the pose kept.
    if (!scored && !source->empty() && !target->empty()) {
      pcl::KdTreeFLANN<pcl::PointXYZ> tree;
      tree.setInputCloud(target);
      fitness = fitness_of(*source, tree, params.max_correspondence_distance);
    }
    result.poses.push_back(pose);
    result.fitness.push_back(fitness);
    result.converged.push_back(converged);
    if (progress) {
      std::ostringstream line;
      line << "view " << i << " (" << v.cloud_file << "): " << how << ", fitness " << fitness
           << " m^2 over " << source->size() << " points";
      progress(line.str());
    }

    const Cloud::Ptr world = finite_points(v.cloud, pose);
    *target += *downsample(world, params.voxel_size);
    target = downsample(target, params.voxel_size);
  }
  return result;
}

PointCloud merge_views(const std::vector<CameraView>& views,
                       const std::vector<Eigen::Isometry3d>& poses) {
  if (poses.size() != views.size())
    throw Error("merge_views: " + std::to_string(views.size()) + " views but " +
                std::to_string(poses.size()) + " poses");
  bool colours = !views.empty(), labels = !views.empty();
  for (const CameraView& v : views) {
    colours = colours && v.cloud.has_colours() && v.cloud.colours.size() == v.cloud.size();
    labels = labels && v.cloud.has_labels() && v.cloud.labels.size() == v.cloud.size();
  }
  PointCloud out;
  for (std::size_t i = 0; i < views.size(); ++i) {
    const PointCloud& c = views[i].cloud;
    for (std::size_t k = 0; k < c.points.size(); ++k) {
      if (!c.points[k].allFinite()) continue;
      out.points.push_back((poses[i] * c.points[k].cast<double>()).cast<float>());
      if (colours) out.colours.push_back(c.colours[k]);
      if (labels) out.labels.push_back(c.labels[k]);
    }
  }
  out.width = static_cast<int>(out.points.size());
  out.height = 1;
  return out;
}

}  // namespace pileplan::grounding
