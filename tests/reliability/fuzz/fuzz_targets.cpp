#include "tests/reliability/fuzz/fuzz_targets.h"
namespace straw::fuzz {
void read_model_sections(const Table& /*root*/) {}
}  // namespace straw::fuzz
