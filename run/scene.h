#pragma once
/// The scene model and its parser: everything a scene file can set, SI throughout, with defaults,
/// read and validated (TOML, toml++) in one place, with the key and line of any error. Each
/// stage takes only its own section (its spec, defined beside the stage).
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/options.h"
#include "probes/probe_spec.h"
#include "render/render_spec.h"
#include "sim/contact_law.h"
#include "sim/prepare.h"
#include "sim/run_spec.h"

namespace granwave {

/// A whole scene.
struct Scene {
  std::string name = "scene";         ///< names the output folder outputs/<name>/
  std::uint64_t seed = 1;             ///< random seed of the packing [1]
  int threads = 0;                    ///< OpenMP threads; 0 = all cores [1]
  Material material;
  PackingSpec packing;
  RunSpec run;
  ProbeSpec probes;
  EventSpec events;
  AnalysisSpec analysis;
  RenderSpec render;
};


/// Reads `path`, applies `overrides` ("key=value", TOML values), validates. Throws InputError
/// naming the file, line and key for unknown keys, wrong types and out-of-range values.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});
/// Parses scene text (the same rules; `origin` names it in messages).
Scene parse_scene(const std::string& text, const std::string& origin, const std::vector<std::string>& overrides = {});
/// The fully resolved scene as TOML, every key with its unit: stored in every output file.
std::string resolved_scene_toml(const Scene& s);
/// The keys whose values differ between scenes `was` and `now`, outside `ignore` (sections such
/// as "render", or top-level keys such as "threads"), each as "key 'k' = <was> there, <now> now".
std::vector<std::string> scene_differences(const Scene& was, const Scene& now, const std::vector<std::string>& ignore);
/// Refuses a --set of a known key outside `sections` (e.g. {"render"}): a command that reads a
/// finished file uses only those keys, and any other would be ignored without a word. `command`
/// names it in the message.
void check_set_sections(const std::vector<std::string>& overrides, const std::vector<std::string>& sections,
                        const std::string& command);
/// One line per key: `key  [unit]  help` (for `--help`).
std::string scene_key_reference();
/// Every key as a Markdown table row: key, default, unit, range, meaning (docs/scene_keys.md,
/// `granwave info --keys`).
std::string scene_key_markdown();
/// The word of key run.method for `m` ("dynamic", "static", "hybrid", "linear").
const char* run_method_name(RunMethod m);

}  // namespace granwave
