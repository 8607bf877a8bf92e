// SPDX-License-Identifier: MIT
// `bristle figures`: the paper's Figs. 1-4 (and a crowding figure beyond the paper) as panel figures,
// an animation of each, and an index page.
#pragma once

#include <filesystem>

namespace bristle::app {

/// Options of `bristle figures`.
struct FiguresOptions {
  std::filesystem::path out_dir = "out/figures";  ///< where figN_*/ and index.html go
  bool quiet = false;                             ///< no progress lines on standard error
  int jobs = 2;                                   ///< figures run at the same time (threads)
};

/// Runs the four shipped figure scenarios, then crowded_follow_leader, and writes DIR/index.html; returns the exit
/// code.
int RunFigures(const FiguresOptions& options);

}  // namespace bristle::app
