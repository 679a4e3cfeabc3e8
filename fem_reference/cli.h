#pragma once
#include <CLI/CLI.hpp>
namespace straw::fem {
/// Adds `straw fem`, `straw beam` and `straw bench fem`.
void register_commands(CLI::App& app, CLI::App& bench);
}
