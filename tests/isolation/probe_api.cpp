// SPDX-License-Identifier: MIT
// Must compile with the behaviors target's include path (the positive control).
#include "bristle/api/controller.h"
#include "bristle/behaviors/registry.h"
int main() { return bristle::FindBehavior("scripted") != nullptr ? 0 : 1; }
