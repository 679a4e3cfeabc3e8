#pragma once
#include <CLI/CLI.hpp>
namespace straw::diagnosis {
void register_commands(CLI::App& app, CLI::App& bench);
}
