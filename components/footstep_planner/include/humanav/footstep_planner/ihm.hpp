#pragma once
// Inverse heightmaps (thesis 5.3.3): per action, a grid centred at the stance sole that stores
// for each cell the lowest point of any part of the body above it while the action executes,
// relative to the stance sole. The collision test (5.5) places it at a state and compares.
//
// The cells under the resting feet (the stance sole, where the swing foot starts and where the
// feet land) are left out: the footprint checks of 5.3.2 (flatness, eq. 5.4) decide there.

#include <humanav/footstep_planner/actions.hpp>
#include <humanav/footstep_planner/terrain.hpp>

#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

namespace humanav::footstep_planner {

/// One IHM for a RIGHT stance sole (a left swing); the left-stance IHM is its mirror image.
struct InverseHeightmap {
  struct Cell {
    float x, y;      // cell centre in the stance sole frame (m)
    float min_z;     // lowest body point above the cell, relative to the stance sole (m)
  };
  std::vector<Cell> cells;   // cells the body passes over; after update_bounds grouped in blocks, lowest first
  /// Square blocks of cells (each with its lowest value and a circle around it): a block whose
  /// lowest body point is above all terrain near it is skipped without reading its cells.
  struct Group {
    float centre_x, centre_y, radius, min_z;
    uint32_t begin, end;
  };
  std::vector<Group> groups;
  double resolution = 0.004;
  double centre_x = 0, centre_y = 0, radius = 0;   // a circle around every cell (set by update_bounds)
  float min_z = 0;                                 // the lowest cell (set by update_bounds)
  void update_bounds();
  /// The circle's centre in the map frame for a stance sole there.
  Eigen::Vector2d centre_at(const Pose2& stance, bool left_stance) const;

  /// (5.5): true when some cell c has h_c >= i_c + z_s, i.e. the body would touch the terrain.
  /// `stance` is the stance sole in the map frame, `stance_z` its height z_s, `left_stance`
  /// mirrors the map; `map_top` is the highest known height (cells above it cannot collide).
  bool collides(const TerrainMap& map, const Pose2& stance, double stance_z, bool left_stance, float map_top) const;
  /// The same test skipping blocks above the terrain (TerrainIndex's tile maxima).
  bool collides(const TerrainMap& map, const TerrainIndex& index, const Pose2& stance, double stance_z,
                bool left_stance) const;
  /// The same with the stance heading's cosine and sine given (the planner tabulates them per bin).
  bool collides(const TerrainMap& map, const TerrainIndex& index, const Pose2& stance, double cos_theta,
                double sin_theta, double stance_z, bool left_stance) const;
  /// The first colliding cell (map frame) for explanations; nullopt when free.
  std::optional<Eigen::Vector3d> first_collision(const TerrainMap& map, const Pose2& stance, double stance_z,
                                                 bool left_stance) const;
  /// Lowest value within `radius` of (x, y) in the stance frame (+inf if none).
  double lowest_near(double x, double y, double radius) const;
};

/// Which IHM an action uses: planar / T steps depend on where the swing foot starts (Context),
/// step-onto / step-down on the height bin (a conservative 1 cm bin of eq. 5.4's height).
struct IhmKey {
  int action = 0;
  Context context = Context::together;
  int height_bin = 0;   // onto: bin b covers heights >= b cm (b = 0 for (0, 1 cm)); down: <= -b cm
  auto tie() const { return std::tie(action, context, height_bin); }
  bool operator<(const IhmKey& o) const { return tie() < o.tie(); }
};

/// The height bin and the height the bin's IHM was animated with, for onto / down.
int height_bin(ActionKind kind, double dz);
double bin_height(ActionKind kind, int bin, double level_tolerance);
inline constexpr int kHeightBins = 8;   // 0..7: [lt, 1), [1, 2) ... [7, 7] cm

class IhmSet {
 public:
  const InverseHeightmap* find(const IhmKey& key) const;
  const InverseHeightmap& standing() const { return standing_; }
  void insert(const IhmKey& key, InverseHeightmap ihm) {
    ihm.update_bounds();
    maps_[key] = std::move(ihm);
  }
  void set_standing(InverseHeightmap ihm) {
    ihm.update_bounds();
    standing_ = std::move(ihm);
  }
  size_t size() const { return maps_.size(); }
  const std::map<IhmKey, InverseHeightmap>& all() const { return maps_; }
  /// What the IHMs were animated from (motion_fingerprint, ihm_generator.hpp): a cache made with
  /// another walking motion is stale.
  uint64_t motion() const { return motion_; }
  void set_motion(uint64_t fingerprint) { motion_ = fingerprint; }

  bool save(const std::string& path) const;
  /// False (and `why`) when the file is missing, truncated or of another version.
  bool load(const std::string& path, std::string& why);

 private:
  bool write(const std::string& path) const;
  std::map<IhmKey, InverseHeightmap> maps_;
  InverseHeightmap standing_;   // the robot standing with its feet together (start and goal checks)
  uint64_t motion_ = 0;
};

}  // namespace humanav::footstep_planner
