// forwarding: remove when compare/diagnosis moves (it includes "bending_test.h" by its old bare name).
#pragma once
#include "cases/src/bending.h"
