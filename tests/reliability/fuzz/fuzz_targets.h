// Model-specific readers the case-file fuzzer also drives (grows as the models land).
#pragma once
#include "cases/src/case_file.h"
namespace straw::fuzz {
void read_model_sections(const Table& root);
}
