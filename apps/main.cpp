// vkinsitu: in situ visualization of particle simulations with headless Vulkan.
#include <cstdio>
#include <map>

#include "apps/commands.hpp"
#include "util/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "vkinsitu: renders particles headlessly with Vulkan (GPU or lavapipe) and composites the\n"
      "images of many ranks. Run `vkinsitu COMMAND --help` for a command's flags."};
  app.require_subcommand(1);
  std::map<CLI::App*, vki::apps::Run> commands;
  for (auto add : {vki::apps::add_info_command, vki::apps::add_render_command}) {
    vki::apps::Run run = add(app);
    commands[app.get_subcommands({}).back()] = run;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    for (auto& [command, run] : commands)
      if (command->parsed()) return run();
  } catch (const vki::UsageError& e) {
    std::fprintf(stderr, "vkinsitu: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vkinsitu: failed: %s\n", e.what());
    return 1;
  }
  return 2;
}
