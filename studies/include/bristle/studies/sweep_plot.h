// SPDX-License-Identifier: MIT
// PNG plots of a sweep, drawn by gnuplot (pngcairo) from DIR/table.csv.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace bristle {

/// What WriteSweepPlots made.
struct PlotResult {
  std::vector<std::filesystem::path> images;  ///< PNG files written (under dir/plots/)
  std::string note;                           ///< why plots are missing, when some are ("" when all were drawn)
};

/// Reads dir/table.csv and draws into dir/plots/: rate.png (success rate with Wilson bars against sigma, one line
/// per behavior/n/--set group), metric.png (each group's main metric against sigma) and, when the table has more
/// than one n, contacts.png (contacts per robot-round against n). The gnuplot script and its data stay beside the
/// images (plots.gp, *.dat) so a plot can be restyled by hand. Without gnuplot, returns a note and no images.
PlotResult WriteSweepPlots(const std::filesystem::path& dir, const std::string& title);

}  // namespace bristle
