// SPDX-License-Identifier: MIT
// bristle: the command line with the shipped behaviors (the library is bristle::cli, app/src/cli_main.cpp).
#include "bristle/cli/main.h"

int main(int argc, char** argv) { return bristle::cli::Main(argc, argv); }
