// Our URDF-based kinematics against orocos KDL (an implementation we did not write), plus
// Jacobians against finite differences and the structure of the Nao model.
#include <humanav/robot/collision.hpp>
#include <humanav/robot/robot_model.hpp>

#include <gtest/gtest.h>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/tree.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <fstream>
#include <random>
#include <sstream>

using namespace humanav::robot;
using humanav::geometry::Pose3;

namespace {

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

JointVector<double> random_configuration(const RobotModel& m, std::mt19937& rng) {
  JointVector<double> q(m.num_variables());
  for (size_t v = 0; v < m.num_variables(); ++v) {
    const auto& j = m.joints()[m.variable_joints()[v]];
    q[v] = std::uniform_real_distribution<double>(j.lower, j.upper)(rng);
  }
  m.apply_mimic(q);
  return q;
}

Pose3 to_pose(const KDL::Frame& f) {
  Pose3 p = Pose3::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) p.linear()(r, c) = f.M(r, c);
  p.translation() = Eigen::Vector3d(f.p.x(), f.p.y(), f.p.z());
  return p;
}

class NaoModel : public ::testing::Test {
 protected:
  RobotModel nao = RobotModel::nao();
};

}  // namespace

TEST_F(NaoModel, HasTheNaoJointsAndFrames) {
  EXPECT_EQ(nao.num_variables(), 26u);  // 2 head + 2x6 arm (with hand) + 2x6 leg
  EXPECT_EQ(nao.variable_name(0), "HeadYaw");
  for (const char* link : {"l_sole", "r_sole", "CameraTop_optical", "RgbdCamera_optical", "l_hand_marker",
                           "r_foot_marker", "ImuTorsoAccelerometer"})
    EXPECT_NO_THROW(nao.link_index(link)) << link;
  const auto& r_hyp = nao.joints()[nao.joint_index("RHipYawPitch")];
  EXPECT_EQ(r_hyp.mimic_master, nao.joint_index("LHipYawPitch"));
  EXPECT_NEAR(nao.joints()[nao.joint_index("HeadPitch")].lower, -0.6720, 1e-9);
  EXPECT_NEAR(nao.joints()[nao.joint_index("RElbowRoll")].upper, 1.5446, 1e-9);
  EXPECT_FALSE(nao.links()[nao.link_index("l_ankle")].shapes.empty());
  EXPECT_THROW(nao.link_index("no_such_link"), std::out_of_range);
}

TEST_F(NaoModel, ForwardKinematicsMatchesKdlOnRandomConfigurations) {
  KDL::Tree tree;
  ASSERT_TRUE(kdl_parser::treeFromString(read(RobotModel::nao_urdf_path()), tree));
  KDL::TreeFkSolverPos_recursive kdl_fk(tree);
  std::map<std::string, unsigned> kdl_index;  // joint name -> KDL q index
  for (auto& [name, element] : tree.getSegments()) {
    const KDL::Segment& seg = GetTreeElementSegment(element);
    if (seg.getJoint().getType() != KDL::Joint::None) kdl_index[seg.getJoint().getName()] = GetTreeElementQNr(element);
  }
  ASSERT_EQ(kdl_index.size(), nao.num_variables());
  std::mt19937 rng(7);
  double worst = 0;
  for (int trial = 0; trial < 200; ++trial) {
    auto q = random_configuration(nao, rng);
    KDL::JntArray kq(tree.getNrOfJoints());
    for (size_t v = 0; v < nao.num_variables(); ++v) kq(kdl_index.at(nao.variable_name(static_cast<int>(v)))) = q[v];
    auto poses = nao.link_poses<double>(q);
    for (size_t l = 1; l < nao.links().size(); ++l) {
      KDL::Frame f;
      ASSERT_GE(kdl_fk.JntToCart(kq, f, nao.links()[l].name), 0) << nao.links()[l].name;
      Pose3 kdl = to_pose(f);
      worst = std::max(worst, (kdl.matrix() - poses[l].matrix()).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(worst, 1e-9);
}

TEST_F(NaoModel, ChainTransformsAgreeWithLinkPoses) {
  std::mt19937 rng(3);
  auto chain = nao.chain("Head", "l_hand_marker");
  auto leg = nao.chain("r_sole", "l_sole");
  for (int trial = 0; trial < 20; ++trial) {
    auto q = random_configuration(nao, rng);
    auto poses = nao.link_poses<double>(q);
    Pose3 expected = poses[nao.link_index("Head")].inverse() * poses[nao.link_index("l_hand_marker")];
    EXPECT_LT((chain.transform<double>(nao, q).matrix() - expected.matrix()).norm(), 1e-12);
    Pose3 feet = poses[nao.link_index("r_sole")].inverse() * poses[nao.link_index("l_sole")];
    EXPECT_LT((leg.transform<double>(nao, q).matrix() - feet.matrix()).norm(), 1e-12);
  }
  auto vars = chain.variables(nao);
  std::vector<std::string> names;
  for (int v : vars) names.push_back(nao.variable_name(v));
  EXPECT_EQ(names, (std::vector<std::string>{"HeadPitch", "HeadYaw", "LShoulderPitch", "LShoulderRoll", "LElbowYaw",
                                             "LElbowRoll", "LWristYaw"}));
  // Through the mimic pair the right leg depends on the left master only.
  auto right = nao.chain("torso", "r_sole").variables(nao);
  EXPECT_EQ(nao.variable_name(right[0]), "LHipYawPitch");
}

TEST_F(NaoModel, JacobianMatchesFiniteDifferences) {
  std::mt19937 rng(11);
  int base = nao.link_index("r_sole"), tip = nao.link_index("l_sole");
  Eigen::Vector3d point(0.02, 0.01, 0.0);
  for (int trial = 0; trial < 10; ++trial) {
    auto q = random_configuration(nao, rng);
    auto J = nao.jacobian(q, tip, point, base);
    auto pose = [&](const JointVector<double>& qq) {
      auto poses = nao.link_poses<double>(qq);
      return Pose3(poses[base].inverse() * poses[tip]);
    };
    Pose3 p0 = pose(q);
    for (size_t v = 0; v < nao.num_variables(); ++v) {
      if (nao.joints()[nao.variable_joints()[v]].mimic_master >= 0) continue;  // follows its master
      JointVector<double> dq = q;
      const double h = 1e-7;
      dq[v] += h;
      nao.apply_mimic(dq);
      Pose3 p1 = pose(dq);
      Eigen::Vector3d lin = (p1 * point - p0 * point) / h;
      Eigen::AngleAxisd aa(p1.linear() * p0.linear().transpose());
      Eigen::Vector3d ang = aa.axis() * aa.angle() / h;
      EXPECT_LT((J.col(v).head<3>() - lin).norm(), 1e-5) << nao.variable_name(static_cast<int>(v));
      EXPECT_LT((J.col(v).tail<3>() - ang).norm(), 1e-5) << nao.variable_name(static_cast<int>(v));
    }
  }
}

TEST_F(NaoModel, SelfCollisionDetectsCrossedArms) {
  RobotCollisionModel collision(nao);
  auto q = nao.zero_configuration();
  collision.update(nao.link_poses<double>(q));
  EXPECT_FALSE(collision.in_self_collision());
  // Left arm swung across the chest into the right arm's space.
  q[nao.variable_index("LShoulderPitch")] = 0.0;
  q[nao.variable_index("LShoulderRoll")] = -0.3;
  q[nao.variable_index("LElbowYaw")] = 0.0;
  q[nao.variable_index("LElbowRoll")] = -1.54;
  q[nao.variable_index("RShoulderRoll")] = 0.3;
  q[nao.variable_index("RElbowRoll")] = 1.54;
  collision.update(nao.link_poses<double>(q));
  EXPECT_TRUE(collision.in_self_collision());
}

TEST_F(NaoModel, TheHeadTurnsOverTheShouldersLevelOrLookingDownButNotFullyUp) {
  // The Nao turns its head through HeadYaw's whole range; only looking far up while turned the
  // back of the head meets the shoulders (its pitch range narrows with yaw). A skull-wide box down
  // to the neck joint touched the shoulders at 35 deg yaw with the head level, and the navigator's
  // views (20 deg down, up to 57 deg aside) counted Head-shoulder contacts at every stop.
  RobotCollisionModel collision(nao);
  auto q = nao.zero_configuration();
  const int yaw = nao.variable_index("HeadYaw"), pitch = nao.variable_index("HeadPitch");
  for (double pitch_deg : {-10.0, 0.0, 10.0, 20.0, 29.0})
    for (double yaw_deg = -119; yaw_deg <= 119; yaw_deg += 7) {
      q[yaw] = yaw_deg * M_PI / 180, q[pitch] = pitch_deg * M_PI / 180;
      collision.update(nao.link_poses<double>(q));
      EXPECT_FALSE(collision.in_self_collision()) << "yaw " << yaw_deg << " pitch " << pitch_deg;
    }
  q[yaw] = 60 * M_PI / 180, q[pitch] = -38 * M_PI / 180;
  collision.update(nao.link_poses<double>(q));
  EXPECT_TRUE(collision.in_self_collision());
}

TEST(RobotModelErrors, MalformedUrdfIsRejected) {
  EXPECT_THROW(RobotModel::from_urdf_string("<robot name='x'><link name='a'/><joint/></robot>"), std::runtime_error);
  EXPECT_THROW(RobotModel::from_urdf_file("/no/such.urdf"), std::runtime_error);
}
