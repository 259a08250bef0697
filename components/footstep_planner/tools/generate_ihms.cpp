// Generates the inverse heightmaps of the Nao action set and writes them to a cache file
// (default: default_ihm_cache_path()); prints what each action's IHM covers.
#include <humanav/footstep_planner/ihm_generator.hpp>

#include <algorithm>
#include <chrono>
#include <iostream>

using namespace humanav::footstep_planner;

float lowest(const InverseHeightmap& m) {
  float z = 1e9f;
  for (const auto& c : m.cells) z = std::min(z, c.min_z);
  return z;
}

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : default_ihm_cache_path();
  const auto t0 = std::chrono::steady_clock::now();
  const IhmSet set = generate_ihms(ActionSet::nao(), {}, [&](const std::string& what) {
    std::cout << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s  " << what << std::endl;
  });
  for (const auto& [key, ihm] : set.all())
    std::cout << "action " << key.action << " " << context_name(key.context) << " bin " << key.height_bin << ": "
              << ihm.cells.size() << " cells, lowest " << lowest(ihm) << " m\n";
  if (!path.empty()) std::cout << (set.save(path) ? "saved " : "could not save ") << path << "\n";
}
