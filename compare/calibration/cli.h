#pragma once
#include <CLI/CLI.hpp>
namespace straw::calibration {
void register_commands(CLI::App& app, CLI::App& bench);
}
