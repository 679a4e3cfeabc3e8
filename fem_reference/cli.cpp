#include "cli.h"
namespace straw::fem {
void register_commands(CLI::App& /*app*/, CLI::App& /*bench*/) {}
}  // namespace straw::fem
