// softgrain config-reference: docs/config_reference.md from the code's defaults.
#include "apps/commands.hpp"
#include "core/config_reference.hpp"

#include <cstdio>

namespace sg::app {

void add_config_reference(CLI::App& app) {
  app.add_subcommand("config-reference", "Print every config key with its default, range and unit (Markdown; "
                                         "docs/config_reference.md is this output)");
}

int run_config_reference() {
  std::fputs(config_reference_markdown().c_str(), stdout);
  return 0;
}

}  // namespace sg::app
