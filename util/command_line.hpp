// CLI11's parse with the project's exit statuses (util/exit_status.hpp): help and version print
// and exit 0; a bad flag or value prints CLI11's message and exits 2, the status of every other
// usage error, where CLI11 alone returns its own codes (105 for a value outside a set).
#pragma once

#include <CLI/CLI.hpp>
#include <optional>

namespace vki {

// The status to exit with now, or nothing where the program goes on.
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  return std::nullopt;
}

}  // namespace vki
