#include <humanav/depth_odometry/aligner.hpp>
#include <humanav/process/cpu_time.hpp>

#include <Eigen/Eigenvalues>
#include <pcl/filters/extract_indices.h>
#include <pcl/common/transforms.h>
#include <pcl/filters/random_sample.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/registration/gicp.h>
#include <pcl/search/kdtree.h>

#include <Eigen/Eigenvalues>

#include <array>
#include <cmath>
#include <ctime>

namespace humanav::depth_odometry {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Gicp = pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>;
using Covariances = Gicp::MatricesVector;

/// PCL's GICP, with access to the covariances it computed for the source, and optionally a
/// planar inner step: PCL's outer loop (correspondences, Mahalanobis matrices
/// M_i = (R C_i^S R^T + C_i^T)^-1, convergence test) is kept; the step that minimises
/// sum d_i^T M_i d_i, d_i = T p_i - q_i (Segal et al. eq. 2) over T solves x, y, z and yaw only.
class ReusingGicp : public Gicp {
 public:
  Gicp::MatricesVectorPtr source_covariances() const { return input_covariances_; }
  Gicp::MatricesVectorPtr target_covariances() const { return target_covariances_; }
  int iterations() const { return nr_iterations_; }

  void estimate_tilt(bool on) {
    if (on)
      rigid_transformation_estimation_ = [this](const Cloud& s, const pcl::Indices& si, const Cloud& t, const pcl::Indices& ti,
                                                Eigen::Matrix4f& T) { estimateRigidTransformationBFGS(s, si, t, ti, T); };
    else
      rigid_transformation_estimation_ = [this](const Cloud& s, const pcl::Indices& si, const Cloud& t, const pcl::Indices& ti,
                                                Eigen::Matrix4f& T) { planar_step(s, si, t, ti, T); };
  }

  void covariances_of(const Cloud::ConstPtr& cloud, Covariances& out) {
    pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
    tree->setInputCloud(cloud);
    computeCovariances<pcl::PointXYZ>(cloud, tree, out);
  }

 private:
  /// GICP's cost over (x, y, z, yaw) of the increment T (target frame, z up), roll = pitch = 0.
  /// PCL's own step with two parameters less: the cost and gradient averaged over the
  /// correspondences as in PCL's functor, minimised by PCL's BFGS with its settings and its
  /// gradient-tolerance stop (which is what keeps a direction that only the in-plane terms
  /// constrain - sliding along a bar - at the guess).
  struct PlanarCost : BFGSDummyFunctor<double, 4> {
    const ReusingGicp& gicp;
    const Cloud& source;
    const pcl::Indices& si;
    const Cloud& target;
    const pcl::Indices& ti;
    PlanarCost(const ReusingGicp& g, const Cloud& s, const pcl::Indices& sidx, const Cloud& t, const pcl::Indices& tidx)
        : gicp(g), source(s), si(sidx), target(t), ti(tidx) {}

    double operator()(const VectorType& x) override {
      double f = 0;
      VectorType g;
      fdf(x, f, g);
      return f;
    }
    void df(const VectorType& x, VectorType& g) override {
      double f = 0;
      fdf(x, f, g);
    }
    void fdf(const VectorType& x, double& f, VectorType& g) override {
      const double c = std::cos(x(3)), s = std::sin(x(3));
      f = 0;
      g.setZero();
      for (size_t i = 0; i < si.size(); ++i) {
        const Eigen::Vector3d p = source[static_cast<size_t>(si[i])].getVector3fMap().cast<double>();
        const Eigen::Vector3d rp(c * p.x() - s * p.y(), s * p.x() + c * p.y(), p.z());
        const Eigen::Vector3d d = rp + x.head<3>() - target[static_cast<size_t>(ti[i])].getVector3fMap().cast<double>();
        const Eigen::Vector3d Md = gicp.mahalanobis(static_cast<size_t>(si[i])) * d;
        f += d.dot(Md);
        g.head<3>() += 2 * Md;
        g(3) += 2 * Md.dot(Eigen::Vector3d(-rp.y(), rp.x(), 0));   // d(R_z p)/d yaw
      }
      const double n = static_cast<double>(si.size());
      f /= n;
      g /= n;
    }
    BFGSSpace::Status checkGradient(const VectorType& g) override {
      const bool done = g.head<3>().norm() < gicp.translation_gradient_tolerance_ && std::abs(g(3)) < gicp.rotation_gradient_tolerance_;
      return done ? BFGSSpace::Success : BFGSSpace::Running;
    }
  };

  void planar_step(const Cloud& source, const pcl::Indices& si, const Cloud& target, const pcl::Indices& ti, Eigen::Matrix4f& T) const {
    if (si.size() < min_number_correspondences_) throw pcl::PCLException("too few correspondences for the planar GICP step");
    Eigen::Matrix<double, 4, 1> x(T(0, 3), T(1, 3), T(2, 3), std::atan2(T(1, 0), T(0, 0)));
    PlanarCost cost(*this, source, si, target, ti);
    BFGS<PlanarCost> bfgs(cost);
    bfgs.parameters.sigma = 0.01;   // PCL's settings (estimateRigidTransformationBFGS)
    bfgs.parameters.rho = 0.01;
    bfgs.parameters.tau1 = 9;
    bfgs.parameters.tau2 = 0.05;
    bfgs.parameters.tau3 = 0.5;
    bfgs.parameters.order = 3;
    bfgs.minimizeInit(x);
    int result = BFGSSpace::Running;
    for (int i = 0; i < max_inner_iterations_ && result == BFGSSpace::Running; ++i) {
      result = bfgs.minimizeOneStep(x);
      if (result) break;
      result = bfgs.testGradient();
    }
    if (result != BFGSSpace::NoProgress && result != BFGSSpace::Success && result != BFGSSpace::Running)
      throw pcl::PCLException("the planar GICP step did not converge");
    if (!x.allFinite()) throw pcl::PCLException("the planar GICP step is not finite");
    Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
    t.topLeftCorner<3, 3>() = Eigen::AngleAxisd(x(3), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    t.topRightCorner<3, 1>() = x.head<3>();
    T = t.cast<float>();
  }
};

/// A small rigid motion as (translation, rotation vector) and back.
Eigen::Matrix<double, 6, 1> to_twist(const geometry::Pose3& p) {
  Eigen::Matrix<double, 6, 1> x;
  const Eigen::AngleAxisd aa(p.linear());
  x << p.translation(), aa.angle() * aa.axis();
  return x;
}

geometry::Pose3 from_twist(const Eigen::Matrix<double, 6, 1>& x) {
  geometry::Pose3 p = geometry::Pose3::Identity();
  const double angle = x.tail<3>().norm();
  if (angle > 1e-12) p.linear() = Eigen::AngleAxisd(angle, x.tail<3>() / angle).toRotationMatrix();
  p.translation() = x.head<3>();
  return p;
}

}  // namespace

using process::thread_cpu_seconds;

std::string validate(const AlignerOptions& o) {
  if (!(o.voxel_size >= 0) || o.voxel_size > 0.5) return "voxel_size must be in [0, 0.5] m";
  if (o.k_correspondences < 5 || o.k_correspondences > 100) return "k_correspondences must be in [5, 100]";
  if (!(o.max_correspondence_distance > 0)) return "max_correspondence_distance must be positive";
  if (!(o.retry_correspondence_distance >= 0)) return "retry_correspondence_distance must be >= 0 (0: no retry)";
  if (o.max_points > 0 && o.max_points < o.min_points) return "max_points must be 0 (all) or at least min_points";
  if (o.max_iterations < 1) return "max_iterations must be >= 1";
  if (!(o.transformation_epsilon > 0) || !(o.rotation_epsilon > 0)) return "epsilons must be positive";
  if (o.min_points < static_cast<size_t>(o.k_correspondences)) return "min_points must be >= k_correspondences";
  if (!(o.inlier_distance > 0) || !(o.max_inlier_rms > 0)) return "inlier_distance and max_inlier_rms must be positive";
  if (!(o.min_overlap >= 0) || o.min_overlap > 1) return "min_overlap must be in [0, 1]";
  if (!(o.noise_reference_range >= 0)) return "noise_reference_range must be >= 0 (0: off)";
  if (!(o.degeneracy_ratio >= 0) || !(o.degeneracy_ratio < 1)) return "degeneracy_ratio must be in [0, 1)";
  return "";
}

struct Aligner::Impl {
  ReusingGicp gicp;
};

Aligner::Aligner(const AlignerOptions& options) : options_(options), impl_(std::make_unique<Impl>()) {
  auto& g = impl_->gicp;
  g.setCorrespondenceRandomness(options_.k_correspondences);
  g.setMaxCorrespondenceDistance(options_.max_correspondence_distance);
  g.setMaximumIterations(options_.max_iterations);
  g.setTransformationEpsilon(options_.transformation_epsilon);
  g.setRotationEpsilon(options_.rotation_epsilon);
  g.setTranslationGradientTolerance(options_.gradient_tolerance);
  g.setRotationGradientTolerance(options_.gradient_tolerance);
  g.estimate_tilt(options_.estimate_tilt);
}

void Aligner::set_estimate_tilt(bool on) { impl_->gicp.estimate_tilt(on); }

Aligner::~Aligner() = default;
Aligner::Aligner(Aligner&&) noexcept = default;
Aligner& Aligner::operator=(Aligner&&) noexcept = default;

namespace {

Cloud::Ptr thinned(const Cloud::Ptr& cloud, double voxel) {
  if (!(voxel > 0) || cloud->empty()) return cloud;
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setLeafSize(static_cast<float>(voxel), static_cast<float>(voxel), static_cast<float>(voxel));
  grid.setInputCloud(cloud);
  Cloud::Ptr out(new Cloud);
  grid.filter(*out);
  return out;
}

}  // namespace

PreparedCloud Aligner::prepare(const Cloud& cloud, double floor_height) const {
  PreparedCloud p;
  p.input_points = cloud.size();
  Cloud::Ptr rest(new Cloud);
  if (options_.remove_ground) {
    // (thesis 5.1) "we filter out points belonging to the ground plane prior to applying GICP" (4.2).
    pointcloud::GroundPlaneOptions ground = options_.ground;
    ground.expected_height = floor_height;
    const auto plane = pointcloud::find_ground_plane(cloud, ground);
    p.ground_found = plane.found;
    p.ground_points = plane.inliers.size();
    if (plane.found) p.ground_plane = plane.coefficients.cast<double>();
    const auto keep = pointcloud::non_ground_indices(cloud.size(), plane);
    rest->reserve(keep.size());
    for (int i : keep) rest->push_back(cloud[static_cast<size_t>(i)]);
  } else {
    *rest = cloud;
  }
  p.points = thinned(rest, options_.voxel_size);
  if (options_.max_points > 0 && p.points->size() > options_.max_points) {
    pcl::RandomSample<pcl::PointXYZ> sample;
    sample.setSample(static_cast<unsigned int>(options_.max_points));
    sample.setSeed(1);
    sample.setInputCloud(p.points);
    Cloud::Ptr fewer(new Cloud);
    sample.filter(*fewer);
    p.points = fewer;
  }
  p.points->is_dense = true;
  return p;
}

namespace {

/// The points of `cloud` whose nearest neighbour in `tree` lies within `distance` times their
/// noise scale: their count and the sum of their squared scaled distances. The scale is 1, or
/// (d / reference_range)^2 beyond reference_range from the origin (the alignment's centre).
struct Near {
  size_t count = 0;
  double squared_sum = 0;
};
double noise_scale(const pcl::PointXYZ& p, double reference_range) {
  if (!(reference_range > 0)) return 1;
  const double d2 = p.getVector3fMap().cast<double>().squaredNorm() / (reference_range * reference_range);
  return std::max(1.0, d2);
}
template <class Tree>
Near near_points(const Tree& tree, const pcl::PointCloud<pcl::PointXYZ>& cloud, double distance, double reference_range = 0) {
  pcl::Indices index(1);
  std::vector<float> squared(1);
  Near n;
  for (const auto& p : cloud) {
    if (tree.nearestKSearch(p, 1, index, squared) < 1) continue;
    const double scale = noise_scale(p, reference_range), scaled = squared[0] / (scale * scale);
    if (scaled > distance * distance) continue;
    ++n.count;
    n.squared_sum += scaled;
  }
  return n;
}

}  // namespace

void Aligner::measure_overlap(const pcl::PointCloud<pcl::PointXYZ>& aligned, Alignment& a) const {
  // (aligned is in the local frame: the origin is the centre, the torso)
  const Near n = near_points(*impl_->gicp.getSearchMethodTarget(), aligned, options_.inlier_distance, options_.noise_reference_range);
  a.overlap = aligned.empty() ? 0 : static_cast<double>(n.count) / static_cast<double>(aligned.size());
  a.inlier_rms = n.count ? std::sqrt(n.squared_sum / static_cast<double>(n.count)) : INFINITY;
}

double Aligner::overlap_at(const PreparedCloud& source, const PreparedCloud& target, const geometry::Pose3& pose, double distance) {
  if (!source.points || !target.points || source.points->empty() || target.points->empty()) return 0;
  pcl::search::KdTree<pcl::PointXYZ> tree;
  tree.setInputCloud(target.points);
  Cloud moved;
  pcl::transformPointCloud(*source.points, moved, Eigen::Affine3f(pose.matrix().cast<float>()));
  return static_cast<double>(near_points(tree, moved, distance).count) / static_cast<double>(moved.size());
}

/// The information of the point-to-plane problem at the solution, H = sum J^T J with
/// J = [n^T, (p x n)^T] (target normals n: the flat direction of GICP's target covariances, p the
/// aligned source point, local frame). Its eigenvectors with small eigenvalues are directions
/// the scene does not constrain; the solution's component along them is replaced by the guess's.
geometry::Pose3 Aligner::remap_degenerate(const Cloud& aligned, const geometry::Pose3& guess, const geometry::Pose3& result,
                                          Alignment& a) const {
  const auto tree = impl_->gicp.getSearchMethodTarget();
  const auto covariances = impl_->gicp.target_covariances();
  if (!tree || !covariances) return result;
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  pcl::Indices index(1);
  std::vector<float> squared(1);
  const double limit = options_.max_correspondence_distance * options_.max_correspondence_distance;
  for (const auto& p : aligned) {
    if (tree->nearestKSearch(p, 1, index, squared) < 1 || squared[0] > limit) continue;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig((*covariances)[static_cast<size_t>(index[0])]);
    const Eigen::Vector3d n = eig.eigenvectors().col(0);   // smallest eigenvalue: the surface normal
    Eigen::Matrix<double, 6, 1> j;
    j << n, p.getVector3fMap().cast<double>().cross(n);
    H += j * j.transpose();
  }
  // The planar directions (x, y, yaw) are the ones odometry drifts in and a bar or an edge leaves
  // free. z too: with the ground removed only tops of objects fix it, and in front of a bar (its
  // top inside the minimum range) GICP slid centimetres up or down per stop, lifting the floor
  // ahead in the heightmap. z is judged against the planar information on its own (treads give
  // z far more information than x, y or yaw, so one block would call those unconstrained).
  // Roll and pitch keep GICP's answer (levelled with the floor afterwards, depth_odometry.hpp).
  const std::array<int, 3> planar{0, 1, 5};
  Eigen::Matrix3d Hp;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) Hp(r, c) = H(planar[r], planar[c]);
  a.planar_information = Hp;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(Hp);
  const double largest = eig.eigenvalues().maxCoeff();
  if (!(largest > 0)) return result;
  // The increment on the left (target frame), as H's Jacobian: result = exp(delta) guess.
  Eigen::Matrix<double, 6, 1> delta = to_twist(result * guess.inverse());
  const Eigen::Vector3d planar_delta(delta(0), delta(1), delta(5));
  Eigen::Vector3d kept = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d v = eig.eigenvectors().col(i);
    if (eig.eigenvalues()(i) < options_.degeneracy_ratio * largest) ++a.degenerate_directions;
    else kept += v * v.dot(planar_delta);
  }
  const bool z_free = H(2, 2) < options_.degeneracy_ratio * largest;
  if (z_free) ++a.degenerate_directions, delta(2) = 0;
  if (!a.degenerate_directions) return result;
  delta(0) = kept(0), delta(1) = kept(1), delta(5) = kept(2);
  return from_twist(delta) * guess;
}

void Aligner::ensure_covariances(PreparedCloud& cloud) const {
  if (cloud.covariances || cloud.points->size() < static_cast<size_t>(options_.k_correspondences)) return;
  auto covariances = std::make_shared<Covariances>();
  impl_->gicp.covariances_of(cloud.points, *covariances);
  cloud.covariances = covariances;
}

PreparedCloud Aligner::transformed(const PreparedCloud& cloud, const geometry::Pose3& pose) {
  PreparedCloud out = cloud;
  out.points.reset(new Cloud);
  pcl::transformPointCloud(*cloud.points, *out.points, Eigen::Affine3f(pose.matrix().cast<float>()));
  out.ground_plane.head<3>() = pose.linear() * cloud.ground_plane.head<3>();
  out.ground_plane[3] = cloud.ground_plane[3] - out.ground_plane.head<3>().dot(pose.translation());
  if (cloud.covariances) {
    const auto& in = *std::static_pointer_cast<Covariances>(cloud.covariances);
    auto rotated = std::make_shared<Covariances>();
    rotated->reserve(in.size());
    const Eigen::Matrix3d R = pose.linear();
    for (const auto& c : in) rotated->push_back(R * c * R.transpose());
    out.covariances = rotated;
  }
  return out;
}

PreparedCloud Aligner::merged(const std::vector<const PreparedCloud*>& clouds) {
  PreparedCloud out;
  out.points.reset(new Cloud);
  auto covariances = std::make_shared<Covariances>();
  for (const auto* c : clouds) {
    if (!c->covariances) continue;   // ensure_covariances() first: a target point needs its covariance
    *out.points += *c->points;
    const auto& in = *std::static_pointer_cast<Covariances>(c->covariances);
    covariances->insert(covariances->end(), in.begin(), in.end());
    out.input_points += c->input_points;
  }
  out.points->is_dense = true;
  out.covariances = covariances;
  return out;
}

/// The result of the GICP run just done: its transform (degenerate directions kept at the guess),
/// overlap and why it is not usable.
void Aligner::finish(Cloud& aligned, const Cloud& source_local, const geometry::Pose3& local_guess,
                     const geometry::Pose3& to_local, Alignment& a) {
  auto& g = impl_->gicp;
  a.converged = g.hasConverged();
  a.transform = to_local.inverse() * geometry::Pose3(g.getFinalTransformation().cast<double>()) * to_local;
  if (options_.degeneracy_ratio > 0 && a.converged && a.transform.matrix().allFinite()) {
    const geometry::Pose3 local = remap_degenerate(aligned, local_guess, to_local * a.transform * to_local.inverse(), a);
    a.transform = to_local.inverse() * local * to_local;
    pcl::transformPointCloud(source_local, aligned, Eigen::Affine3f(local.matrix().cast<float>()));
  }
  measure_overlap(aligned, a);
  if (!a.converged)
    a.failure = "GICP did not converge";
  else if (!a.transform.matrix().allFinite())
    a.failure = "GICP returned a non-finite transform";
  else if (a.overlap < options_.min_overlap || !(a.inlier_rms <= options_.max_inlier_rms))
    a.failure = "GICP result does not fit: " + std::to_string(static_cast<int>(100 * a.overlap)) + " % of the points within " +
                std::to_string(static_cast<int>(1000 * options_.inlier_distance)) + " mm of the previous cloud (need " +
                std::to_string(static_cast<int>(100 * options_.min_overlap)) + " %), RMS " +
                std::to_string(1000 * a.inlier_rms) + " mm" +
                (options_.noise_reference_range > 0
                     ? " (distances beyond " + std::to_string(options_.noise_reference_range).substr(0, 4) + " m scaled by (d / it)^2)"
                     : "");
}

Alignment Aligner::align(PreparedCloud& source, PreparedCloud& target, const geometry::Pose3& guess, const Eigen::Vector3d& centre,
                         bool wide_retry) {
  Alignment a;
  const double t0 = thread_cpu_seconds();
  if (source.points->size() < options_.min_points || target.points->size() < options_.min_points) {
    a.failure = "too few points to align (" + std::to_string(source.points->size()) + " and " +
                std::to_string(target.points->size()) + " after ground removal and thinning, need " +
                std::to_string(options_.min_points) + ")";
    a.seconds = thread_cpu_seconds() - t0;
    return a;
  }
  auto& g = impl_->gicp;
  const geometry::Pose3 to_local(Eigen::Translation3d(-centre));
  Cloud::Ptr source_local(new Cloud), target_local(new Cloud);
  pcl::transformPointCloud(*source.points, *source_local, Eigen::Affine3f(to_local.matrix().cast<float>()));
  pcl::transformPointCloud(*target.points, *target_local, Eigen::Affine3f(to_local.matrix().cast<float>()));
  g.setInputSource(source_local);
  if (source.covariances) g.setSourceCovariances(std::static_pointer_cast<Covariances>(source.covariances));
  g.setInputTarget(target_local);
  if (target.covariances) g.setTargetCovariances(std::static_pointer_cast<Covariances>(target.covariances));
  const geometry::Pose3 local_guess = to_local * guess * to_local.inverse();
  Cloud aligned;
  g.align(aligned, local_guess.matrix().cast<float>());
  a.iterations = g.iterations();
  source.covariances = g.source_covariances();
  finish(aligned, *source_local, local_guess, to_local, a);
  // A turn in place that slipped leaves the guess several degrees off: points 1.5 m away then sit
  // beyond max_correspondence_distance of their match, and GICP stops in a wrong minimum. Again
  // from the same guess with a wide basin, refined with the normal distance, judged alike.
  if (wide_retry && !a.failure.empty() && options_.retry_correspondence_distance > options_.max_correspondence_distance) {
    Alignment wide;
    g.setMaxCorrespondenceDistance(options_.retry_correspondence_distance);
    g.align(aligned, local_guess.matrix().cast<float>());
    wide.iterations = a.iterations + g.iterations();
    const Eigen::Matrix4f coarse = g.getFinalTransformation();
    g.setMaxCorrespondenceDistance(options_.max_correspondence_distance);
    if (g.hasConverged()) g.align(aligned, coarse), wide.iterations += g.iterations();
    finish(aligned, *source_local, local_guess, to_local, wide);
    wide.retried = true;
    if (wide.failure.empty()) {
      a = wide;
    } else {
      a.failure += "; again with " + std::to_string(static_cast<int>(100 * options_.retry_correspondence_distance)) +
                   " cm correspondences: " + wide.failure;
      a.iterations = wide.iterations;
    }
  }
  a.seconds = thread_cpu_seconds() - t0;
  return a;
}

}  // namespace humanav::depth_odometry
