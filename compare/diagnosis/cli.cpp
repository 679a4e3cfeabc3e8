#include "cli.h"
namespace straw::diagnosis {
void register_commands(CLI::App& /*app*/, CLI::App& /*bench*/) {}
}  // namespace straw::diagnosis
