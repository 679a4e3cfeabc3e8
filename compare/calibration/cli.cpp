#include "cli.h"
namespace straw::calibration {
void register_commands(CLI::App& /*app*/, CLI::App& /*bench*/) {}
}  // namespace straw::calibration
