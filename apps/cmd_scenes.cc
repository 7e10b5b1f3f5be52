// jamscale scenes: the shipped scenes, what each reproduces and its cost.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "cli_common.h"
#include "commands.h"
#include "scene.h"

namespace jamscale::cli {

namespace {

// An installed binary's scenes (PREFIX/bin/jamscale, PREFIX/share/jamscale/scenes), else the checkout's.
std::string default_scenes_dir() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / JAMSCALE_INSTALL_DATA_DIR / "scenes";
    if (fs::is_directory(installed, ec)) return installed.string();
  }
  return JAMSCALE_DATA_DIR "/scenes";
}

}  // namespace

void add_scenes(CLI::App& root) {
  auto scenes_dir = std::make_shared<std::string>(default_scenes_dir());
  CLI::App* sc = root.add_subcommand("scenes", "List the shipped scenes (data/scenes/) with what they reproduce and their estimated cost.");
  sc->add_option("--dir", *scenes_dir, "Folder of scenes")->capture_default_str();
  sc->callback([scenes_dir] {
    namespace fs = std::filesystem;
    if (!fs::is_directory(*scenes_dir)) reject("--dir", *scenes_dir, "a folder of scene files (TOML)");
    std::vector<std::string> files;
    for (const auto& e : fs::recursive_directory_iterator(*scenes_dir))
      if (e.path().extension() == ".toml") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      std::string cost = "cost not estimated";
      std::ifstream in(f);
      std::string line;
      while (std::getline(in, line) && (line.empty() || line[0] == '#'))
        if (const auto at = line.find("Estimated cost"); at != std::string::npos) cost = line.substr(line.find(':', at) + 2);
      try {
        if (const auto c = load_collection(f)) {
          std::printf("%s\n    %s; a collection of %zu scenes, run one after the other\n    %s\n", fs::relative(f, *scenes_dir).c_str(),
                      c->description.c_str(), c->scenes.size(), cost.c_str());
          continue;
        }
        const Scene s = load_scene(f);
        std::printf("%s\n    %s; %zu points\n    %s\n", fs::relative(f, *scenes_dir).c_str(), s.description.c_str(),
                    s.points(), cost.c_str());
      } catch (const SceneError& e) {
        std::printf("%s\n    (does not parse: %s)\n", f.c_str(), printable(e.what()).c_str());
      }
    }
  });
}

}  // namespace jamscale::cli
