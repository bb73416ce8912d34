#include "mapping/pcl_icp.hpp"

#include <cmath>

#ifdef TAGALONG_HAVE_PCL
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/transformation_estimation_2D.h>
#endif

#include "core/error.hpp"

namespace tagalong::mapping {

#ifdef TAGALONG_HAVE_PCL
bool PclIcpOptions::available() const { return true; }

namespace {
pcl::PointCloud<pcl::PointXYZ>::Ptr to_cloud(const ScanPoints& sp) {
  auto c = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  c->reserve(sp.size());
  for (const auto& p : sp.pts) c->push_back(pcl::PointXYZ(float(p.x()), float(p.y()), 0.0f));
  return c;
}
}  // namespace

PclIcpResult match_pcl_icp(const ScanPoints& reference, const ScanPoints& current, const Pose2& seed,
                           const PclIcpOptions& opt) {
  PclIcpResult out;
  out.motion = seed;
  if (reference.size() < 3 || current.size() < 3) return out;
  using Icp = pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>;
  Icp icp;
  icp.setTransformationEstimation(
      pcl::make_shared<pcl::registration::TransformationEstimation2D<pcl::PointXYZ, pcl::PointXYZ>>());
  icp.setInputSource(to_cloud(current));
  icp.setInputTarget(to_cloud(reference));
  icp.setMaximumIterations(opt.max_iterations);
  icp.setMaxCorrespondenceDistance(opt.max_corr_dist_m);
  icp.setTransformationEpsilon(opt.transformation_epsilon);
  icp.setEuclideanFitnessEpsilon(opt.fitness_epsilon);
  Eigen::Matrix4f guess = Eigen::Matrix4f::Identity();
  const float c = float(std::cos(seed.theta_rad)), s = float(std::sin(seed.theta_rad));
  guess(0, 0) = c;
  guess(0, 1) = -s;
  guess(1, 0) = s;
  guess(1, 1) = c;
  guess(0, 3) = float(seed.x_m);
  guess(1, 3) = float(seed.y_m);
  pcl::PointCloud<pcl::PointXYZ> aligned;
  icp.align(aligned, guess);
  out.converged = icp.hasConverged();
  if (!out.converged) return out;
  const Eigen::Matrix4f T = icp.getFinalTransformation();
  if (!T.allFinite()) return out;
  out.motion = Pose2(T(0, 3), T(1, 3), std::atan2(T(1, 0), T(0, 0)));
  out.ok = true;
  return out;
}
#else
bool PclIcpOptions::available() const { return false; }
PclIcpResult match_pcl_icp(const ScanPoints&, const ScanPoints&, const Pose2& seed, const PclIcpOptions&) {
  PclIcpResult out;
  out.motion = seed;
  return out;
}
#endif

}  // namespace tagalong::mapping
