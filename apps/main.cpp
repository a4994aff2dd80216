// vkinsitu: in situ visualization of particle simulations with headless Vulkan.
#include <cstdio>
#include <map>
#include <optional>
#include <string>

#include "apps/commands.hpp"
#include "util/command_line.hpp"
#include "util/error.hpp"
#include "util/exit_status.hpp"

namespace {

// CLI11 accepts `--flag ''` as given-but-empty; every option of ours needs a value.
void require_values(const CLI::App& command) {
  for (const CLI::Option* option : command.get_options()) {
    if (option->count() == 0 || option->get_expected_max() == 0) continue;
    for (const std::string& value : option->results())
      VKI_REQUIRE(!value.empty(), vki::UsageError, option->get_name() << ": empty value");
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "vkinsitu: renders particles headlessly with Vulkan (GPU or lavapipe) and composites the\n"
      "images of many ranks. Run `vkinsitu COMMAND --help` for a command's flags."};
  app.require_subcommand(1);
  std::map<CLI::App*, vki::apps::Run> commands;
  for (auto add :
       {vki::apps::add_info_command, vki::apps::add_render_command, vki::apps::add_demo_command}) {
    vki::apps::Run run = add(app);
    commands[app.get_subcommands({}).back()] = run;
  }
  if (argc > 1) {
    std::string first = argv[1];
    bool known = first == "-h" || first == "--help";
    for (auto& [command, run] : commands) known = known || command->get_name() == first;
    if (!known) {
      std::fprintf(stderr, "vkinsitu: error: unknown %s '%s' (commands: info, render, demo)\n",
                   first[0] == '-' ? "option" : "command", first.c_str());
      return 2;
    }
  }
  if (const std::optional<int> status = vki::parse_command_line(app, argc, argv)) return *status;
  return vki::run_reporting_errors("vkinsitu", [&] {
    for (auto& [command, run] : commands) {
      if (!command->parsed()) continue;
      require_values(*command);
      return run();
    }
    return 2;
  });
}
