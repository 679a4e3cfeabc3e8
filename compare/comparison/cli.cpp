#include "cli.h"
namespace straw::comparison {
void register_commands(CLI::App& /*app*/, CLI::App& /*bench*/) {}
}  // namespace straw::comparison
