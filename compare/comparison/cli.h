#pragma once
#include <CLI/CLI.hpp>
namespace straw::comparison {
void register_commands(CLI::App& app, CLI::App& bench);
}
