// A scene: everything about a scan of (phi, gdot) points, read from TOML.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "run.h"

namespace jamscale {

// A scene file that cannot be used: one line naming the file, the key, the
// value and the accepted range.
struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Scene {
  std::string name;
  std::string description;
  std::string path;
  std::string text;             // the file as read, kept with every output
  RunParams base;               // phi and gdot are set per point
  bool dt_given = false;
  std::vector<double> phi;
  std::vector<double> gdot;
  std::vector<std::string> observables{"T", "S", "P", "omega", "Z"};
  double checkpoint_seconds = 300.0;

  std::size_t points() const { return phi.size() * gdot.size(); }
  // Point k: phi[k / gdot.size()], gdot[k % gdot.size()], seed base.seed + k.
  RunParams point(std::size_t k) const;
};

// Parses and validates (every point's parameters, with the key named).
Scene parse_scene_text(const std::string& text, const std::string& path);
Scene load_scene(const std::string& path);

// The scene as TOML (toml++'s writer), with a header comment: what a scaled
// scene (pipeline --budget) is stored as.
std::string scene_to_toml(const Scene& s, const std::string& comment);

// FNV-1a hash of the scene text, hex: identifies a scene across runs.
std::string scene_hash(const std::string& text);

}  // namespace jamscale
