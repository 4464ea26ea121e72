#pragma once
/// --export FILE.glb and --html FILE.html of plan, compare, extract and view.
#include <CLI/CLI.hpp>
#include <string>

#include "gltf_export.hpp"

namespace primgrasp::cli {

struct ViewOptions {
  std::string glb;   ///< --export: the glTF binary
  std::string html;  ///< --html: the self-contained viewer page

  /// Adds --export and --html to `command`.
  void add_to(CLI::App* command);
  bool any() const { return !glb.empty() || !html.empty(); }
};

/// Writes what `options` asks for (each file through a temporary renamed into place).
void write_views(const ViewOptions& options, const ViewContent& content, const HandModel& hand);

}  // namespace primgrasp::cli
