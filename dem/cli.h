#pragma once
#include <CLI/CLI.hpp>
namespace straw::dem {
/// Adds `straw dem` and `straw bench dem`.
void register_commands(CLI::App& app, CLI::App& bench);
}
