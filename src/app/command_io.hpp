#pragma once
// What every sub-command does at its edges: load the configuration with the command's
// own overrides, and write its JSON.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "commands.hpp"
#include "gk/config/config.hpp"

namespace gk::app {

/// The configuration of --config and --set, then `extra` overrides (e.g. from --seed);
/// nullopt after logging the error naming the file, line and key.
/// `beneath`: the command's own defaults, beneath the file and --set (loadConfig).
std::optional<Config> loadCommandConfig(const ConfigOptions& options, const std::vector<std::string>& extra = {},
                                        const std::vector<std::string>& beneath = {});

/// The simulated world `goalkeeper sim` and the benches run unless the configuration names
/// another (sim.preset): the measured one, not the kind one.
inline const std::vector<std::string> kSimCommandDefaults{"sim.preset=realistic"};

/// "sim.seed=S" for a --seed option, nothing for -1 (the configuration's own seed).
std::vector<std::string> seedOverride(int seed);

/// Writes `text` to `path` atomically (a temporary file renamed over it); kExitOk, or
/// kExitFailure after logging the error under `option`, the command-line option that named
/// the path (--json, --out, ...).
int writeTextFile(const std::string& path, const std::string& text, std::string_view option = "--json");

/// writeTextFile for JSON: refuses (kExitFailure, logged) a text that is not valid JSON.
int writeJsonFile(const std::string& path, const std::string& json, std::string_view option = "--json");

} // namespace gk::app
