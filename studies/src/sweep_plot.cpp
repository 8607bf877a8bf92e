// SPDX-License-Identifier: MIT
#include "bristle/studies/sweep_plot.h"

#include <fmt/format.h>
#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "bristle/studies/files.h"
#include "bristle/studies/sweep.h"

namespace bristle {
namespace {

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

// gnuplot's single-quoted strings end only at a single quote, which is doubled to appear inside.
std::string GnuplotString(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) quoted += c == '\'' ? std::string("''") : std::string(1, c);
  return quoted + "'";
}

std::string ShellQuote(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

bool HaveGnuplot() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t Column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? header.size() : static_cast<std::size_t>(it - header.begin());
  }
  std::string At(const std::vector<std::string>& row, const std::string& name) const {
    const std::size_t column = Column(name);
    return column < row.size() ? row[column] : std::string();
  }
};

Table ReadTable(const std::filesystem::path& file) {
  Table table;
  std::ifstream in(file);
  std::string line;
  if (std::getline(in, line)) table.header = SplitCsvLine(line);
  while (std::getline(in, line)) {
    if (!line.empty()) table.rows.push_back(SplitCsvLine(line));
  }
  return table;
}

// A missing value becomes gnuplot's NaN, which it leaves out of a line.
std::string DataValue(const std::string& text) { return text.empty() ? "NaN" : text; }

}  // namespace

PlotResult WriteSweepPlots(const std::filesystem::path& dir, const std::string& title) {
  PlotResult result;
  const Table table = ReadTable(dir / "table.csv");
  if (table.rows.empty()) {
    result.note = "no plots: " + (dir / "table.csv").string() + " has no rows";
    return result;
  }
  if (!HaveGnuplot()) {
    result.note = "no plots: gnuplot is not installed (Debian package gnuplot-nox; scripts/setup installs it)";
    return result;
  }
  const std::filesystem::path plots = dir / "plots";
  std::filesystem::create_directories(plots);

  // Columns between `noise` and `runs` are the swept --set keys; a group is everything but the noise.
  const std::size_t noise_column = table.Column("noise");
  const std::size_t runs_column = table.Column("runs");
  std::vector<std::string> axis_names(table.header.begin() + static_cast<std::ptrdiff_t>(noise_column + 1),
                                      table.header.begin() + static_cast<std::ptrdiff_t>(runs_column));
  // A label names only what varies between the plot's lines (the whole configuration made the legend half the
  // image); what every line shares goes into the title. A text value stands alone ("robust"), a number keeps its
  // key ("max_hops=1", "n=24").
  auto parts_of = [&](const std::vector<std::string>& row, bool with_robots) {
    std::vector<std::pair<std::string, std::string>> parts{{"", row[0]}};
    if (with_robots) parts.emplace_back("n", row[1]);
    for (std::size_t a = 0; a < axis_names.size(); ++a) {
      const std::string& name = axis_names[a];
      const std::size_t dot = name.rfind('.');
      parts.emplace_back(dot == std::string::npos ? name : name.substr(dot + 1), row[noise_column + 1 + a]);
    }
    return parts;
  };
  std::vector<bool> varies;
  std::vector<std::pair<std::string, std::string>> first_parts;
  for (const auto& row : table.rows) {
    const auto parts = parts_of(row, true);
    if (first_parts.empty()) {
      first_parts = parts;
      varies.assign(parts.size(), false);
    }
    for (std::size_t k = 0; k < parts.size() && k < first_parts.size(); ++k) {
      varies[k] = varies[k] || parts[k].second != first_parts[k].second;
    }
  }
  auto part_text = [](const std::pair<std::string, std::string>& part) {
    const bool numeric = !part.second.empty() && part.second.find_first_not_of("0123456789.-+e") == std::string::npos;
    return part.first.empty() || !numeric ? part.second : part.first + "=" + part.second;
  };
  auto group_label = [&](const std::vector<std::string>& row, bool with_robots) {
    const auto parts = parts_of(row, true);
    std::string label;
    for (std::size_t k = 0; k < parts.size(); ++k) {
      if (!varies[k] || (!with_robots && parts[k].first == "n" && k == 1)) continue;
      if (!label.empty()) label += ' ';
      label += part_text(parts[k]);
    }
    return label.empty() ? part_text(parts[0]) : label;
  };
  std::string shared;
  for (std::size_t k = 0; k < first_parts.size(); ++k) {
    if (varies[k]) continue;
    if (!shared.empty()) shared += ", ";
    shared += part_text(first_parts[k]);
  }
  const std::string subtitle = shared.empty() ? std::string() : " (" + shared + ")";

  std::vector<std::string> order;
  std::map<std::string, std::vector<const std::vector<std::string>*>> groups;
  std::set<std::string> robot_counts;
  std::set<std::string> noises;
  for (const auto& row : table.rows) {
    const std::string label = group_label(row, true);
    if (!groups.contains(label)) order.push_back(label);
    groups[label].push_back(&row);
    robot_counts.insert(row[1]);
    noises.insert(row[noise_column]);
  }

  std::ostringstream script;
  script << "# Written by bristle sweep from table.csv; run `gnuplot plots.gp` in this folder to redraw.\n"
         << "set terminal pngcairo noenhanced size 960,600 font 'DejaVu Sans,11'\n"
         << "set grid\nset datafile missing 'NaN'\n"
         // Below the plot, in as many columns as fit: the plot keeps the image's width. One line of
         // space (height 1) keeps the key clear of the x-axis label above it.
         << "set key below horizontal maxrows 3 reverse Left samplen 2 height 1\n"
         // The x axis starts and ends at the data, 2% either side so end points and their bars stay visible (not
         // rounded out to the next tic, such as sigma -0.1).
         << "set autoscale xfix\nset offsets graph 0.02, graph 0.02, 0, 0\n";
  std::vector<std::string> rate_plots;
  std::vector<std::string> metric_plots;
  std::set<std::string> metric_names;
  for (std::size_t g = 0; g < order.size(); ++g) {
    const auto& rows = groups[order[g]];
    const std::string behavior = (*rows.front())[0];
    const std::string metric = MainMetric(behavior);
    const std::string data = fmt::format("group{}.dat", g);
    std::ofstream out(plots / data);
    out << "# noise rate ci_low ci_high " << (metric.empty() ? "metric" : metric) << "\n";
    for (const auto* row : rows) {
      out << fmt::format("{} {} {} {} {}\n", table.At(*row, "noise"), DataValue(table.At(*row, "rate")),
                         DataValue(table.At(*row, "ci_low")), DataValue(table.At(*row, "ci_high")),
                         metric.empty() ? std::string("NaN") : DataValue(table.At(*row, metric)));
    }
    rate_plots.push_back(fmt::format("{} using 1:2:3:4 with yerrorlines lw 2 pt 7 title {}", GnuplotString(data),
                                     GnuplotString(order[g])));
    if (!metric.empty()) {
      metric_plots.push_back(fmt::format("{} using 1:5 with linespoints lw 2 pt 7 title {}", GnuplotString(data),
                                         GnuplotString(order[g])));
      metric_names.insert(metric);
    }
  }
  auto join = [](const std::vector<std::string>& parts) { return fmt::format("{}", fmt::join(parts, ", \\\n     ")); };
  std::vector<std::string> images;
  if (noises.size() > 1) {
    script << "set output 'rate.png'\nset title "
           << GnuplotString(title + ": success rate (Wilson 95% interval)" + subtitle) << "\n"
           << "set xlabel 'distance noise sigma (room units)'\nset ylabel 'success rate'\nset yrange [-0.05:1.05]\n"
           << "plot " << join(rate_plots) << "\n";
    images.emplace_back("rate.png");
    if (!metric_plots.empty()) {
      const std::string names = fmt::format("{}", fmt::join(metric_names, ", "));
      script << "set output 'metric.png'\nset title "
             << GnuplotString(title + ": " + names + " (mean over runs)" + subtitle) << "\n"
             << "set ylabel " << GnuplotString(names + " (room units or fraction)") << "\nset autoscale y\n"
             << "plot " << join(metric_plots) << "\n";
      images.emplace_back("metric.png");
    }
  }
  if (robot_counts.size() > 1) {
    // Crowding: contacts per robot-round against n, one line per noise level and --set group.
    std::vector<std::string> order_n;
    std::map<std::string, std::vector<const std::vector<std::string>*>> by_noise;
    for (const auto& row : table.rows) {
      const std::string label = group_label(row, false) + (noises.size() > 1 ? " sigma=" + row[noise_column] : "");
      if (!by_noise.contains(label)) order_n.push_back(label);
      by_noise[label].push_back(&row);
    }
    std::vector<std::string> contact_plots;
    for (std::size_t g = 0; g < order_n.size(); ++g) {
      auto rows = by_noise[order_n[g]];
      std::sort(rows.begin(), rows.end(),
                [](const auto* a, const auto* b) { return std::stod((*a)[1]) < std::stod((*b)[1]); });
      const std::string data = fmt::format("contacts{}.dat", g);
      std::ofstream out(plots / data);
      out << "# robots rr_contacts_per_robot_round rw_contacts_per_robot_round mean_contact_rounds\n";
      for (const auto* row : rows) {
        out << fmt::format("{} {} {} {}\n", (*row)[1], DataValue(table.At(*row, "rr_contacts_per_robot_round")),
                           DataValue(table.At(*row, "rw_contacts_per_robot_round")),
                           DataValue(table.At(*row, "mean_contact_rounds")));
      }
      contact_plots.push_back(fmt::format("{} using 1:2 with linespoints lw 2 pt 7 title {}", GnuplotString(data),
                                          GnuplotString(order_n[g] + " robot-robot")));
      contact_plots.push_back(fmt::format("{} using 1:3 with linespoints lw 2 pt 5 dt 2 title {}", GnuplotString(data),
                                          GnuplotString(order_n[g] + " robot-wall")));
    }
    script << "set output 'contacts.png'\nset title "
           << GnuplotString(title + ": contacts begun per robot-round" + subtitle) << "\n"
           << "set xlabel 'robots n'\nset ylabel 'contacts per robot-round'\nset autoscale y\nset yrange [0:*]\n"
           << "plot " << join(contact_plots) << "\n";
    images.emplace_back("contacts.png");
  }
  if (images.empty()) {
    result.note = "no plots: the sweep has one noise level and one n";
    return result;
  }
  WriteFileAtomic(plots / "plots.gp", script.str());
  const std::string command = "cd " + ShellQuote(plots.string()) + " && gnuplot plots.gp 2>gnuplot.log";
  if (std::system(command.c_str()) != 0) {
    result.note = "gnuplot failed; see " + (plots / "gnuplot.log").string();
    return result;
  }
  for (const auto& image : images) result.images.push_back(plots / image);
  return result;
}

}  // namespace bristle
