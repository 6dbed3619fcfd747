#include "command_io.hpp"

#include "gk/common/json.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <system_error>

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

int writeTextFile(const std::string& path, const std::string& text, std::string_view option) {
  // Atomically: the text goes to a temporary file beside `path`, which is renamed over it only
  // once every byte is written and flushed, so that a full disk or a kill mid-write leaves the
  // previous file whole, never a truncated one.
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  bool ok = false;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    ok = static_cast<bool>(out);
    out.close();
    ok = ok && static_cast<bool>(out);
  }
  std::error_code ec;
  if (ok) {
    std::filesystem::rename(tmp, path, ec);
    ok = !ec;
  }
  if (!ok) {
    std::filesystem::remove(tmp, ec);
    spdlog::error("{} {}: cannot write the file{}", option, path, ec ? ": " + ec.message() : std::string());
    return kExitFailure;
  }
  return kExitOk;
}

int writeJsonFile(const std::string& path, const std::string& json, std::string_view option) {
  // Every --json file is checked before it is written: a NaN or an unescaped quote is this
  // program's error, said here, never an invalid file for the user's tools to choke on.
  if (const std::optional<std::string> error = jsonSyntaxError(json)) {
    spdlog::error("{} {}: not written: the JSON this command made is invalid ({}); please report it", option, path,
                  *error);
    return kExitFailure;
  }
  return writeTextFile(path, json, option);
}

} // namespace gk::app
