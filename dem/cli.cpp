#include "cli.h"
namespace straw::dem {
void register_commands(CLI::App& /*app*/, CLI::App& /*bench*/) {}
}  // namespace straw::dem
