#include "command_io.hpp"

#include <fstream>

#include <spdlog/spdlog.h>

namespace gk::app {

std::optional<Config> loadCommandConfig(const ConfigOptions& options, const std::vector<std::string>& extra,
                                        const std::vector<std::string>& beneath) {
  std::vector<std::string> sets = options.sets;
  sets.insert(sets.end(), extra.begin(), extra.end());
  try {
    Config config = loadConfig(options.path, sets, beneath);
    if (!config.preset_overridden.empty()) {
      std::string keys;
      for (const std::string& k : config.preset_overridden) keys += (keys.empty() ? "" : ", ") + k;
      spdlog::warn("sim.preset {}: {} of its settings are set by the configuration or --set instead: {}",
                   choiceName(kSimPresetChoices, config.sim.preset), config.preset_overridden.size(), keys);
    }
    return config;
  } catch (const ConfigError& e) {
    spdlog::error("{}", e.what());
    return std::nullopt;
  }
}

std::vector<std::string> seedOverride(int seed) {
  if (seed < 0) return {};
  return {"sim.seed=" + std::to_string(seed)};
}

int writeTextFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) {
    spdlog::error("--json {}: cannot write the file", path);
    return kExitFailure;
  }
  return kExitOk;
}

} // namespace gk::app
