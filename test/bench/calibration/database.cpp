#include "database.hpp"

#include <humanav/sim/simulator.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace humanav::calibration::bench {
namespace {

MotionStatus motion_status(const sim::WalkStatus& s) {
  MotionStatus m;
  m.command_id = s.command_id;
  m.reason = s.reason;
  switch (s.state) {
    case sim::WalkState::moving_joints: m.state = MotionState::moving; break;
    case sim::WalkState::done: m.state = MotionState::done; break;
    case sim::WalkState::rejected: m.state = MotionState::rejected; break;
    case sim::WalkState::fallen: m.state = MotionState::fallen; break;
    default: m.state = MotionState::other; break;
  }
  return m;
}

sim::JointTrajectory to_sim(const TrajectoryPlan& plan, uint32_t id) {
  sim::JointTrajectory t;
  t.id = id;
  t.joint_names = plan.joint_names;
  for (const auto& p : plan.points) t.points.push_back({p.positions, p.time_from_start_ns});
  return t;
}

/// "no marker: low contrast (12 levels)" -> "no marker: low contrast": counts group by cause.
std::string reason_class(const std::string& reason) {
  const auto cut = reason.find_first_of("(0123456789");
  std::string r = reason.substr(0, cut);
  while (!r.empty() && (r.back() == ' ' || r.back() == ',')) r.pop_back();
  return r;
}

/// Drives one posture on the simulator: trajectory, settle, image; the raw capture or why not.
class PostureDriver {
 public:
  PostureDriver(sim::Simulator& simulator, const RecordOptions& options) : sim_(simulator), options_(options) {}

  std::optional<Capture> measure(const robot::JointVector<double>& target, bool via_neutral,
                                 const robot::JointVector<double>& neutral, std::string& failure) {
    if (!reading_) settle_first_reading();
    const TrajectoryPlan plan = plan_posture_trajectory(sim_.nominal_model(), *reading_, target,
                                                        via_neutral ? std::optional(neutral) : std::nullopt, options_.motion);
    const uint32_t id = next_id_++;
    const sim::CommandResult accepted = sim_.command(to_sim(plan, id));
    if (!accepted.accepted) {
      failure = "the robot rejected the trajectory: " + accepted.reason;
      return std::nullopt;
    }
    PostureSession session(id, plan.duration_ns(), sim_.now_ns(), options_.settle);
    while (!session.finished()) {
      const sim::SimulatorOutputs& out = sim_.step();
      const int64_t now = sim_.now_ns();
      if (out.status) session.on_status(motion_status(*out.status), now);
      if (out.joints) {
        reading_ = out.joints->positions;
        session.on_joints(out.joints->stamp_ns, out.joints->positions);
      }
      if (out.top_camera && session.wants_image(out.top_camera->stamp_ns))
        session.on_image(out.top_camera->stamp_ns, out.top_camera->rgb);
      session.advance(now);
    }
    if (!session.capture()) failure = session.failure();
    return session.capture();
  }

 private:
  void settle_first_reading() {
    while (!reading_) {
      const auto& out = sim_.step();
      if (out.joints) reading_ = out.joints->positions;
    }
  }

  sim::Simulator& sim_;
  const RecordOptions& options_;
  std::optional<robot::JointVector<double>> reading_;
  uint32_t next_id_ = 1;
};

}  // namespace

std::vector<Observation> Database::observations() const {
  std::vector<Observation> out;
  for (const auto& e : entries) out.push_back(e.observation);
  return out;
}

int Database::count(int end_effector) const {
  int n = 0;
  for (const auto& e : entries) n += e.observation.end_effector == end_effector;
  return n;
}

Database record_database(sim::Simulator& simulator, const CalibrationModel& model, const CalibrationParameters& initial,
                         const RecordOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  const int64_t sim_start = simulator.now_ns();
  const int chains = static_cast<int>(model.end_effectors().size());
  const int per_chain = (options.postures + chains - 1) / chains;
  PoolConfig pool_config;
  pool_config.postures_per_end_effector = static_cast<int>(std::ceil(per_chain * options.pool_reserve));
  pool_config.seed = simulator.options().seed;
  const Pool pool = generate_pool(model, initial, pool_config);

  Database db;
  db.seed = simulator.options().seed;
  PostureDriver driver(simulator, options);
  const auto neutral = model.neutral_configuration();
  std::vector<int> measured(chains, 0);
  int last_chain = -1, exported = 0;
  if (!options.image_folder.empty()) std::filesystem::create_directories(options.image_folder);
  for (const Posture& posture : pool.postures) {
    const int e = posture.end_effector;
    if (measured[e] >= per_chain || static_cast<int>(db.entries.size()) >= options.postures) continue;
    ++db.attempted;
    std::string failure;
    const auto capture = driver.measure(posture.joints, options.motion.via_neutral_between_chains && e != last_chain,
                                        neutral, failure);
    last_chain = capture ? e : -1;   // after a failure, start the next posture from the neutral one
    MeasureOutcome outcome = capture ? observation_from_capture(posture, *capture, options.check)
                                     : MeasureOutcome::failed(failure);
    if (outcome.observation) {
      if (auto problem = observation_problem(model, *outcome.observation); !problem.empty())
        outcome = MeasureOutcome::failed(problem);
    }
    if (!outcome.observation) {
      ++db.skipped[reason_class(outcome.failure)];
      continue;
    }
    if (!options.image_folder.empty() && exported < options.images && model.end_effectors()[e].name.find("hand") != std::string::npos) {
      cv::Mat bgr;
      cv::cvtColor(capture->image, bgr, cv::COLOR_RGB2BGR);
      char name[64];
      std::snprintf(name, sizeof name, "/view_%03d.png", exported++);
      cv::imwrite(options.image_folder + name, bgr);
    }
    Entry entry{posture, *outcome.observation};
    entry.posture.joints = entry.observation.joints;
    db.entries.push_back(std::move(entry));
    ++measured[e];
    if (options.progress && db.entries.size() % 25 == 0)
      std::fprintf(stderr, "[bench calibration] recorded %zu/%d postures (%d skipped), %.0f s\n", db.entries.size(),
                   options.postures, db.attempted - static_cast<int>(db.entries.size()),
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count());
  }
  db.sim_seconds = 1e-9 * static_cast<double>(simulator.now_ns() - sim_start);
  db.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return db;
}

Database subsample(const Database& db, int postures, int end_effectors) {
  const int per_chain = (postures + end_effectors - 1) / end_effectors;
  Database out = db;
  out.entries.clear();
  std::vector<int> kept(end_effectors, 0);
  for (const auto& e : db.entries)
    if (kept.at(e.observation.end_effector)++ < per_chain) out.entries.push_back(e);
  return out;
}

void save_database(const Database& db, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out.precision(17);
  out << "humanav-calibration-database 1\nseed " << db.seed << "\nattempted " << db.attempted << "\nsim_seconds "
      << db.sim_seconds << "\nwall_seconds " << db.wall_seconds << "\n";
  for (const auto& [reason, n] : db.skipped) out << "skipped " << n << " " << reason << "\n";
  for (const auto& e : db.entries) {
    out << "entry " << e.observation.end_effector << " " << e.observation.pixel.x() << " " << e.observation.pixel.y() << " "
        << e.posture.predicted.x() << " " << e.posture.predicted.y() << " " << e.observation.joints.size();
    for (Eigen::Index v = 0; v < e.observation.joints.size(); ++v) out << " " << e.observation.joints[v];
    out << "\n";
  }
}

Database load_database(const std::string& path, const CalibrationModel& model) {
  std::ifstream in(path);
  std::string line, word;
  if (!std::getline(in, line) || line != "humanav-calibration-database 1")
    throw std::runtime_error(path + ": not a calibration database");
  Database db;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    s >> word;
    if (word == "seed") s >> db.seed;
    else if (word == "attempted") s >> db.attempted;
    else if (word == "sim_seconds") s >> db.sim_seconds;
    else if (word == "wall_seconds") s >> db.wall_seconds;
    else if (word == "skipped") {
      int n;
      s >> n >> std::ws;
      std::getline(s, word);
      db.skipped[word] = n;
    } else if (word == "entry") {
      Entry e;
      long size;
      s >> e.observation.end_effector >> e.observation.pixel.x() >> e.observation.pixel.y() >> e.posture.predicted.x() >>
          e.posture.predicted.y() >> size;
      if (size != static_cast<long>(model.robot().num_variables())) throw std::runtime_error(path + ": wrong joint count");
      e.observation.joints.resize(size);
      for (long v = 0; v < size; ++v) s >> e.observation.joints[v];
      if (!s) throw std::runtime_error(path + ": bad line: " + line);
      e.posture.end_effector = e.observation.end_effector;
      e.posture.joints = e.observation.joints;
      db.entries.push_back(std::move(e));
    }
  }
  return db;
}

}  // namespace humanav::calibration::bench
