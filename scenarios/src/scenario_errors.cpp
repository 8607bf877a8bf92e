// SPDX-License-Identifier: MIT
// Scenario errors: their text, the edit distance behind "did you mean", and the pre-scans (key depth,
// characters toml++ 3.3 mishandles).
#include "bristle/scenarios/scenario.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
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
#include <vector>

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

namespace {

// The code point starting at text[i] and its length in bytes, or nullopt where the bytes there are not
// well-formed UTF-8 (RFC 3629: no overlong forms, surrogates or code points above U+10FFFF).
std::optional<std::pair<std::uint32_t, std::size_t>> DecodeUtf8(std::string_view text, std::size_t i) {
  const auto lead = static_cast<unsigned char>(text[i]);
  if (lead < 0x80) return std::pair<std::uint32_t, std::size_t>{lead, 1};
  const std::size_t length = lead >= 0xC2 && lead <= 0xDF ? 2 : lead >= 0xE0 && lead <= 0xEF ? 3
                             : lead >= 0xF0 && lead <= 0xF4                 ? 4
                                                                            : 0;
  if (length == 0 || i + length > text.size()) return std::nullopt;
  std::uint32_t code = lead & (0x7FU >> length);
  for (std::size_t k = 1; k < length; ++k) {
    const auto next = static_cast<unsigned char>(text[i + k]);
    if ((next & 0xC0U) != 0x80U) return std::nullopt;
    code = (code << 6U) | (next & 0x3FU);
  }
  const std::uint32_t smallest = length == 2 ? 0x80 : length == 3 ? 0x800 : 0x10000;
  if (code < smallest || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return std::nullopt;
  return std::pair<std::uint32_t, std::size_t>{code, length};
}

// "U+00E9", or "byte 0xFF" where the text is not UTF-8.
std::string DescribeCharacter(std::string_view text, std::size_t i) {
  std::array<char, 32> buffer{};
  if (const auto decoded = DecodeUtf8(text, i)) {
    std::snprintf(buffer.data(), buffer.size(), "U+%04X", static_cast<unsigned>(decoded->first));
  } else {
    std::snprintf(buffer.data(), buffer.size(), "byte 0x%02X", static_cast<unsigned>(static_cast<unsigned char>(text[i])));
  }
  return buffer.data();
}

}  // namespace

// toml++ 3.3 (Debian 12's libtomlplusplus-dev) asks is_non_ascii_horizontal_whitespace() about a
// non-ASCII character wherever whitespace may stand: between tokens, and after a backslash in a basic
// string (an escape, or a line-ending backslash and the blanks after it). That generated table reaches
// __builtin_unreachable() for U+00A1..U+0499 and U+FCE6..U+FEFE, which is undefined behaviour
// (marzer/tomlplusplus #190 and #295, fixed upstream by PR #305, after 3.3). Valid TOML 1.0 has no
// non-ASCII character in any of those places except first on a line after a line-ending backslash, so
// the scan refuses them all before toml++ sees the text. It follows strings and comments as toml++
// does, and bare values as toml++ does (to a value terminator, with no string inside); toml++ stops
// at its first error, so where the two could disagree (after malformed text) toml++ never gets that
// far, except inside a bare value, which toml++ scans to its end before judging it.
UnsafeCharacter FirstUnsafeCharacter(std::string_view text) {
  int line = 1;
  std::size_t line_start = 0;
  const auto found = [&](std::size_t at, const std::string& what) {
    int column = 1;
    for (std::size_t k = line_start; k < at; ++k) column += (static_cast<unsigned char>(text[k]) & 0xC0U) != 0x80U;
    return UnsafeCharacter{line, column, DescribeCharacter(text, at) + what};
  };
  const auto newline = [&](std::size_t at) {
    ++line;
    line_start = at + 1;
  };
  const auto non_ascii = [&](std::size_t at) {
    return at < text.size() && static_cast<unsigned char>(text[at]) >= 0x80;
  };
  const auto blank = [&](std::size_t at) { return at < text.size() && (text[at] == ' ' || text[at] == '\t'); };
  std::size_t i = text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;  // a byte-order mark, which toml++ skips
  // Where a value starts (after '=', or in an array after '[' or ','), a bare value (anything but a
  // quote, '[' or '{') runs to a value terminator, and toml++ tests each of its characters as a
  // possible terminator, quotes and brackets included: no string opens inside one.
  bool expect_value = false;
  std::vector<char> open;  // the '[' arrays and '{' inline tables the current value is inside
  const auto terminates_value = [&](std::size_t at) {
    const char t = text[at];
    return t == ' ' || t == '\t' || t == ']' || t == '}' || t == ',' || t == '#' || t == '\n' || t == '\r';
  };
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      newline(i++);
      if (open.empty()) expect_value = false;
    } else if (c == '#') {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (expect_value && c == '[') {
      open.push_back(c);  // an array: its first element is a value too
      ++i;
    } else if (expect_value && c == '{') {
      open.push_back(c);  // an inline table: keys first
      expect_value = false;
      ++i;
    } else if (expect_value && !terminates_value(i) && c != '"' && c != '\'') {
      for (; i < text.size() && !terminates_value(i); ++i) {
        if (non_ascii(i)) return found(i, " in a bare value");
      }
      expect_value = false;
    } else if (c == '=') {
      expect_value = true;
      ++i;
    } else if (c == ',') {
      expect_value = !open.empty() && open.back() == '[';
      ++i;
    } else if (c == ']' || c == '}') {
      if (!open.empty()) open.pop_back();
      expect_value = false;
      ++i;
    } else if (c == '"' || c == '\'') {
      expect_value = false;
      const std::string closing(text.substr(i, 3) == std::string(3, c) ? 3 : 1, c);
      const bool multi_line = closing.size() == 3;
      i += closing.size();
      while (i < text.size()) {
        if (text.substr(i, closing.size()) == closing) {
          i += closing.size();
          // A multi-line string may end with one or two quotes of its own before the closing three.
          for (int extra = 0; multi_line && extra < 2 && i < text.size() && text[i] == c; ++extra) ++i;
          break;
        }
        if (text[i] == '\n') {
          if (!multi_line) break;  // toml++ reports the unterminated string here
          newline(i++);
          continue;
        }
        if (c != '"' || text[i] != '\\') {
          ++i;
          continue;
        }
        // After a backslash toml++ skips blanks when it looks for a line end, testing each character.
        std::size_t k = i + 1;
        while (blank(k)) ++k;
        if (non_ascii(k)) return found(k, " after a backslash in a string");
        if (!multi_line || k >= text.size() || (text[k] != '\n' && text[k] != '\r')) {
          i += 2;  // an escape: its letter cannot end the string
          continue;
        }
        // A line-ending backslash: toml++ skips blanks and line ends, then tests the next character.
        i = k;
        while (blank(i) || (i < text.size() && (text[i] == '\n' || text[i] == '\r'))) {
          if (text[i] == '\n') newline(i);
          ++i;
        }
        if (non_ascii(i)) return found(i, " first on a line after a line-ending backslash in a string");
      }
    } else if (non_ascii(i)) {
      return found(i, " outside a string or comment");
    } else {
      ++i;
    }
  }
  return {};
}

std::optional<std::size_t> FirstInvalidUtf8(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const auto decoded = DecodeUtf8(text, i);
    if (!decoded) return i;
    i += decoded->second;
  }
  return std::nullopt;
}

// The pre-scans and size limits of ParseScenario, before toml++ sees any of the text.
void CheckInputLimits(std::string_view text, const std::string& file, std::span<const Override> overrides) {
  if (text.size() > kMaxScenarioBytes) {
    throw ScenarioError(file, file, 0, 0, "", SizeProblem("the scenario is", text.size()),
                        "at most " + std::to_string(kMaxScenarioBytes) + " bytes", "");
  }
  if (const UnsafeCharacter bad = FirstUnsafeCharacter(text); bad.line > 0) {
    throw ScenarioError(Where(file, bad.line, bad.column), file, bad.line, bad.column, "",
                        "malformed TOML: " + bad.problem,
                        "non-ASCII characters inside \"quoted strings\" and # comments only (and not first on a "
                        "line continued by a backslash: toml++ 3.3 cannot read that)",
                        "");
  }
  if (const int line = FirstTooDeepKeyLine(text, kMaxKeyDepth); line > 0) {
    throw ScenarioError(Where(file, line, 1), file, line, 1, "",
                        "a key or table is nested more than " + std::to_string(kMaxKeyDepth) + " levels deep",
                        "tables nested at most " + std::to_string(kMaxKeyDepth) + " levels", "");
  }
  for (const Override& item : overrides) {
    if (FirstTooDeepKeyLine(item.key + " = " + item.value, kMaxKeyDepth) > 0) {
      throw ScenarioError(item.origin.substr(0, 80), item.origin.substr(0, 80), 0, 0, "",
                          "a key or table is nested more than " + std::to_string(kMaxKeyDepth) + " levels deep",
                          "tables nested at most " + std::to_string(kMaxKeyDepth) + " levels", "");
    }
    if (item.value.size() + item.key.size() > kMaxOverrideBytes) {
      throw ScenarioError(item.origin.substr(0, 80) + "...", item.origin.substr(0, 80), 0, 0, "",
                          SizeProblem("the value is", item.value.size() + item.key.size()),
                          "at most " + std::to_string(kMaxOverrideBytes) + " bytes", "");
    }
  }
}

void CheckOverrideIsUtf8(const Override& item) {
  if (const auto bad = FirstInvalidUtf8(item.value)) {
    throw ScenarioError(item.origin.substr(0, 80), item.origin.substr(0, 80), 0, 0, item.key,
                        fmt::format("the value is not UTF-8 text (byte 0x{:02X} at byte {} of the value)",
                                    static_cast<unsigned char>(item.value[*bad]), *bad + 1),
                        "a TOML value, or UTF-8 text", "");
  }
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
