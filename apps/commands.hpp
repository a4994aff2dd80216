// The subcommands of the `vkinsitu` tool. Each registers its flags on the CLI11 app and returns
// the function that runs it; main() maps UsageError to exit status 2 and other errors to 1.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace vki::apps {

using Run = std::function<int()>;

Run add_info_command(CLI::App& app);
Run add_render_command(CLI::App& app);
Run add_demo_command(CLI::App& app);

}  // namespace vki::apps
