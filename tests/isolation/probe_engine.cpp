// SPDX-License-Identifier: MIT
// Must NOT compile with the behaviors target's include path: behaviors cannot see the engine.
#include "bristle/engine/world.h"
