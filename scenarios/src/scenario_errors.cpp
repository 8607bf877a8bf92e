// SPDX-License-Identifier: MIT
// Scenario errors: their text, the edit distance behind "did you mean", and the depth pre-scan.
#include "bristle/scenarios/scenario.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>

#include "scenario_internal.h"

namespace bristle {

std::string SizeProblem(const std::string& what, std::size_t bytes) {
  return what + " " + std::to_string(bytes) + " bytes long";
}

// toml++ builds (and later frees) one nested table per key part recursively, so a key such as
// a.a.a... with 100,000 parts overflows the stack. This scan measures how deep each key sits
// (its [table] header, the inline tables around it and its own dotted parts) before toml++ sees
// the text; strings and comments are skipped. It returns the 1-based line of the first key
// deeper than `limit` levels, or 0 when there is none.
int FirstTooDeepKeyLine(std::string_view text, std::size_t limit) {
  int line = 1;
  bool in_key = true;               // at a line start, after '{' or after ',' inside an inline table
  bool header = false;              // the key being read is a [table] or [[array]] header
  std::size_t dots = 0;             // dots in the key being read
  std::size_t table_depth = 0;      // levels of the last [table] header
  std::size_t outer = 0;            // levels above the key being read
  std::size_t last_key = 0;         // levels of the key whose value is being read
  std::vector<char> open;           // value brackets: '[' (array) and '{' (inline table)
  std::vector<std::size_t> outers;  // `outer` outside each open bracket
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"' || c == '\'') {
      const std::string close(text.substr(i, 3) == std::string(3, c) ? 3 : 1, c);
      std::size_t j = i + close.size();
      while (j < text.size() && text.substr(j, close.size()) != close) {
        if (text[j] == '\n') ++line;
        if (c == '"' && text[j] == '\\') ++j;  // escapes only in basic strings
        ++j;
      }
      i = j + close.size() - 1;
      continue;
    }
    if (c == '#') {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
      continue;
    }
    if (c == '\n') {
      ++line;
      if (open.empty()) {
        if (in_key && header) table_depth = dots + 1;
        in_key = true;
        header = false;
        dots = 0;
        outer = table_depth;
      }
      continue;
    }
    if (in_key && c == '}' && !open.empty()) {
      in_key = false;  // an empty inline table: close it below
    }
    if (in_key) {
      if (c == '[' && open.empty() && dots == 0) {
        header = true;
        outer = 0;
      }
      if (c == '.' && outer + ++dots + 1 > limit) return line;
      if (c == '=') {
        in_key = false;
        last_key = outer + dots + 1;
      }
      continue;
    }
    if (c == '[' || c == '{') {
      open.push_back(c);
      outers.push_back(outer);
      if (c == '{') {
        outer = last_key;
        if (outer + 1 > limit) return line;
        in_key = true;
        dots = 0;
      }
    } else if ((c == ']' || c == '}') && !open.empty()) {
      open.pop_back();
      outer = outers.back();
      outers.pop_back();
    } else if (c == ',' && !open.empty() && open.back() == '{') {
      in_key = true;
      dots = 0;
    }
  }
  return 0;
}

std::string FormatNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string Where(const std::string& file, int line, int column) {
  if (line <= 0) return file;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

std::string ComposeMessage(const std::string& where, const std::string& key, const std::string& problem,
                           const std::string& allowed, const std::string& suggestion) {
  std::string message = where + ": ";
  if (!key.empty()) message += key + ": ";
  message += problem;
  if (!allowed.empty()) message += "; allowed: " + allowed;
  if (!suggestion.empty()) message += "; did you mean '" + suggestion + "'?";
  return message;
}

std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + cost});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string NodeTypeWord(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a floating-point number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

ScenarioError::ScenarioError(const std::string& where, std::string file, int line, int column, std::string key,
                             std::string problem, std::string allowed, std::string suggestion)
    : std::runtime_error(ComposeMessage(where, key, problem, allowed, suggestion)),
      m_file(std::move(file)),
      m_line(line),
      m_column(column),
      m_key(std::move(key)),
      m_problem(std::move(problem)),
      m_allowed(std::move(allowed)),
      m_suggestion(std::move(suggestion)) {}

ScenarioError Scenario::ErrorAt(std::string_view key, std::string problem, std::string allowed) const {
  SourceRef ref{file.empty() ? name : file, file.empty() ? name : file, 0, 0};
  if (const auto it = sources.find(key); it != sources.end()) ref = it->second;
  return ScenarioError(ref.where, ref.file, ref.line, ref.column, std::string(key), std::move(problem),
                       std::move(allowed), "");
}

std::string NearestKey(std::string_view key, std::span<const std::string> candidates) {
  std::string best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const std::string& candidate : candidates) {
    std::size_t distance = EditDistance(key, candidate);
    // A right leaf under the wrong table ("diameter" for "robot.diameter") is close too.
    const std::size_t dot = candidate.rfind('.');
    if (dot != std::string::npos && key == std::string_view(candidate).substr(dot + 1)) distance = 1;
    if (distance < best_distance) {
      best_distance = distance;
      best = candidate;
    }
  }
  // Close means at most a third of the longer word changed (and at least 1 edit allowed).
  const std::size_t limit = std::max<std::size_t>(1, std::max(key.size(), best.size()) / 3);
  return best_distance <= limit ? best : std::string();
}

}  // namespace bristle
