// SPDX-License-Identifier: MIT
// The TOML loader. This is the only translation unit that includes toml++ (it is heavy to compile).
#include "bristle/scenarios/scenario.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <toml++/toml.h>

#include "bristle/api/controller.h"
#include "bristle/registry/registry.h"

namespace bristle {
namespace {

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;
constexpr std::int64_t kMaxRobots = 1'000'000;
constexpr std::int64_t kMaxRounds = 1'000'000'000;
// Random placement leaves a 1% gap around every body; discs cannot pack denser than a
// hexagonal lattice (pi / sqrt(12) of the area), so a swarm above that can never be placed.
constexpr double kHexPackingDensity = 0.9069;
// Input limits: a scenario is a few kilobytes; these bound memory and time (and toml++'s
// recursive teardown of deeply nested tables) for any file or --set value.
constexpr std::size_t kMaxScenarioBytes = 1U << 20;
constexpr std::size_t kMaxOverrideBytes = 64U << 10;
constexpr std::size_t kMaxKeyDepth = 64;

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
  bool in_key = true;              // at a line start, after '{' or after ',' inside an inline table
  bool header = false;             // the key being read is a [table] or [[array]] header
  std::size_t dots = 0;            // dots in the key being read
  std::size_t table_depth = 0;     // levels of the last [table] header
  std::size_t outer = 0;           // levels above the key being read
  std::size_t last_key = 0;        // levels of the key whose value is being read
  std::vector<char> open;          // value brackets: '[' (array) and '{' (inline table)
  std::vector<std::size_t> outers; // `outer` outside each open bracket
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
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a floating-point number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    case toml::node_type::none: break;
  }
  return "nothing";
}

// ---- colours --------------------------------------------------------------------------------

// The names of render.palette.NAME. The renderer (which this library does not link) has the same
// list as bristle::render::PaletteColorNames(); tests/scenarios checks that they are equal.
std::vector<std::string> MakePaletteNames() {
  std::vector<std::string> names;
  for (int i = 0; i < kStatusCount; ++i) names.emplace_back(StatusName(static_cast<Status>(i)));
  for (const char* name : {"background", "wall", "beacon", "ring", "band", "trail", "text"}) names.emplace_back(name);
  return names;
}

std::string PaletteNameList() {
  std::string list;
  for (const std::string& name : PaletteNames()) list += (list.empty() ? "" : ", ") + name;
  return list;
}

constexpr const char* kColorForms = "\"#rrggbb\" or \"#rrggbbaa\" (hex digits; aa = opacity, ff opaque)";

// ---- the key table -------------------------------------------------------------------------

// Defaults of world keys are read from WorldDef, so the table never disagrees with the engine.
std::vector<KeySpec> MakeKeys() {
  const WorldDef d;
  const auto N = [](double value) { return FormatNumber(value); };
  return {
      {"name", KeyType::Text, "the file name without .toml", "any text", "",
       "scenario name: output folder and summary"},
      {"description", KeyType::Text, "\"\"", "any text", "", "one line shown by `bristle list`"},
      {"robots", KeyType::Int, "15", "1 .. 1000000 (and they must fit in the room)", "robots",
       "swarm size n; with [[placement.robots]] it defaults to the number listed"},
      {"rounds", KeyType::Int, "3000", "1 .. 1000000000", "rounds",
       "round limit (a run may end earlier when its criterion holds)"},
      {"seed", KeyType::Int, "1", "0 .. 9223372036854775807", "",
       "seeds the distance noise and (by default) the placement"},
      {"behavior.name", KeyType::Text, "\"rendezvous_leader\"", "a registered behavior (`bristle list`)", "",
       "the controller every robot runs"},
      {"room.size", KeyType::Real, N(d.room_size), "> 0 .. 10000", "room units",
       "side of the square walled room (paper: 10)"},
      {"robot.diameter", KeyType::Real, N(d.robot.diameter), "> 0 .. room.size / 2", "room units",
       "body diameter (paper: 0.25)"},
      {"robot.max_step", KeyType::Real, N(d.robot.max_step), "0 .. 4 x robot.diameter", "room units per round",
       "largest forward distance in a round (paper: 0.10)"},
      {"robot.max_turn_deg", KeyType::Real, N(d.robot.max_turn * kDegreesPerRadian), "0 .. 180", "degrees per round",
       "largest heading change in a round (paper: 10)"},
      {"sensing.noise", KeyType::Text, "\"gaussian\"", "\"gaussian\", \"lognormal\", \"outlier\"", "",
       "distance error: gaussian = true + N(0, sigma^2) (paper II.B); lognormal = true x exp(N(0, sigma^2)) "
       "(RSSI-like); "
       "outlier = gaussian with a share outlier_fraction replaced by uniform values; all clamped at 0"},
      {"sensing.sigma", KeyType::Real, N(d.sensing.sigma), "0 .. 1e9", "room units",
       "standard deviation of each distance reading's error"},
      {"sensing.range", KeyType::Real, N(d.sensing.range), "0 .. 1e9 (0 = unlimited)", "room units",
       "robots farther than this (centre to centre) cannot be read"},
      {"radio.range", KeyType::Real, N(d.radio.range), "0 .. 1e9 (0 = unlimited)", "room units",
       "broadcasts reach only robots within this distance"},
      {"sensing.outlier_fraction", KeyType::Real, N(d.sensing.outlier_fraction), "0 .. 1", "",
       "noise outlier: share of readings replaced by a uniform value in [0, outlier_max]"},
      {"sensing.outlier_max", KeyType::Real, N(d.sensing.outlier_max), "0 .. 1e9 (0 = the full scale)", "room units",
       "noise outlier: top of the uniform outlier value; 0 = sensing.range, or the room's diagonal when unlimited"},
      {"sensing.bits", KeyType::Int, N(d.sensing.bits), "0 .. 32 (0 = exact)", "bits",
       "quantize readings to 2^bits levels over [0, sensing.range or the room's diagonal] (8 = RSSI-like)"},
      {"sensing.period", KeyType::Int, N(d.sensing.period), "1 .. 1000000", "rounds",
       "a fresh reading every k rounds; in between the robot sees its last reading again"},
      {"sensing.max_neighbors", KeyType::Int, N(d.sensing.max_neighbors), "0 .. 10000000 (0 = all)", "robots",
       "only the nearest k robots are readable in a round"},
      {"sensing.dropout", KeyType::Real, N(d.sensing.dropout), "0 .. 1", "",
       "probability that one reading is missing in a round"},
      {"radio.max_bytes", KeyType::Int, N(static_cast<double>(d.radio.max_bytes)), "0 .. 64", "bytes",
       "payload cap of one broadcast"},
      {"radio.loss", KeyType::Real, N(d.radio.loss), "0 .. 1", "",
       "probability that one delivery (sender to one receiver) is lost"},
      {"faults.dead_sensors", KeyType::List, "[]", "UIDs 1 .. n", "", "robots whose distance sensor gives nothing"},
      {"faults.dead_sensor_round", KeyType::Int, "1", "1 .. 1000000000", "round",
       "first round the dead sensors are dead"},
      {"faults.dead_radios", KeyType::List, "[]", "UIDs 1 .. n", "", "robots whose radio neither sends nor receives"},
      {"faults.dead_radio_round", KeyType::Int, "1", "1 .. 1000000000", "round",
       "first round the dead radios are dead"},
      {"faults.stuck", KeyType::List, "[]", "UIDs 1 .. n", "",
       "robots whose motors stop (they stand still whatever they command)"},
      {"faults.stuck_round", KeyType::Int, "1", "1 .. 1000000000", "round", "first round the stuck robots stop"},
      {"faults.speed_bias", KeyType::Real, "0", "0 .. 10", "",
       "sd of a per-robot speed factor drawn once: speed x (1 + N(0, sd^2))"},
      {"faults.turn_bias_deg", KeyType::Real, "0", "0 .. 180", "degrees per round",
       "sd of a per-robot turn offset drawn once"},
      {"faults.speed_noise", KeyType::Real, "0", "0 .. 10", "", "sd of per-round multiplicative speed noise"},
      {"faults.turn_noise_deg", KeyType::Real, "0", "0 .. 180", "degrees per round",
       "sd of per-round additive turn noise"},
      {"threads", KeyType::Int, N(d.threads), "1 .. 256", "threads",
       "threads for the per-robot phases (used from 128 robots on); any value gives the same bits"},
      {"physics.substeps", KeyType::Int, N(d.physics.substeps), "1 .. 1000", "Box2D steps per round",
       "physics resolution of a round"},
      {"physics.velocity_iterations", KeyType::Int, N(d.physics.velocity_iterations), "1 .. 100", "",
       "Box2D velocity solver iterations per substep"},
      {"physics.position_iterations", KeyType::Int, N(d.physics.position_iterations), "1 .. 100", "",
       "Box2D position solver iterations per substep"},
      {"physics.drive_force", KeyType::Real, N(d.physics.drive_force), "> 0 .. 1e6",
       "robot masses x room units / round^2", "most force the bristles exert to track the command"},
      {"physics.drive_torque", KeyType::Real, N(d.physics.drive_torque), "> 0 .. 1e6",
       "robot masses x room units^2 / round^2", "most torque the bristles exert to track the turn"},
      {"physics.ground_friction", KeyType::Real, N(d.physics.ground_friction), "0 .. 1000", "x drive_force",
       "hold of a robot standing still; below about 1.5 a driving robot can shove it"},
      {"physics.contact_friction", KeyType::Real, N(d.physics.contact_friction), "0 .. 10", "",
       "Coulomb friction between bodies"},
      {"physics.no_reverse", KeyType::Bool, d.physics.no_reverse ? "true" : "false", "true, false", "",
       "bristles block sliding backwards"},
      {"placement.seed", KeyType::Int, "the value of seed", "0 .. 9223372036854775807", "",
       "seed of the random placement (set it to vary noise and placement separately)"},
      {"field.enabled", KeyType::Bool, "true for behavior circle, else false", "true, false", "",
       "place the potential field P, a beacon robots can measure (no body)"},
      {"field.x", KeyType::Real, "room.size / 2", "0 .. room.size", "room units", "position of P"},
      {"field.y", KeyType::Real, "room.size / 2", "0 .. room.size", "room units", "position of P"},
      {"field.radius", KeyType::Real, "the behavior's radius parameter, else 0", "0 .. room.size", "room units",
       "target circle around P, drawn in frames"},
      {"field.band", KeyType::Real,
       "the band the behavior steers for (behavior.params.band; wide_band in the robust circle), else 0",
       "0 .. room.size", "room units", "width of the band around the circle, drawn in frames"},
      {"render.width", KeyType::Int, "800", "16 .. 8192", "pixels", "frame width"},
      {"render.height", KeyType::Int, "800", "16 .. 8192", "pixels", "frame height"},
      {"render.every", KeyType::Int, "10", "1 .. 1000000000", "rounds", "a frame after every k-th round"},
      {"render.trail", KeyType::Int, "0", "0 .. 100000", "rounds", "trail of the last k positions (0 = none)"},
      {"render.contact_rings", KeyType::Bool, "false", "true, false", "",
       "a small ring at each point where bodies touch, in frames, figure panels and video"},
      {"render.fps", KeyType::Int, "30", "1 .. 240", "frames per second", "video frame rate"},
      {"render.background", KeyType::Text, "\"#ffffff\"", "\"#rrggbb\" or \"#rrggbbaa\"", "",
       "background of frames, figures and viewer.html (the same colour as render.palette.background)"},
      {"render.palette.NAME", KeyType::Text, "the paper's palette (docs/rendering.md)",
       "\"#rrggbb\" or \"#rrggbbaa\"; NAME one of " + PaletteNameList(), "",
       "colour of one thing drawn in frames, figures and viewer.html, such as render.palette.leader = \"#d62728\""},
      {"render.antialias", KeyType::Int, "4", "1 (off), 4 (edge coverage), 9 (3 x 3), 16 (4 x 4)", "samples per pixel",
       "anti-aliasing of frames and figures: 4 ramps every edge over one pixel; 9 and 16 also supersample 3 x 3 or 4 x "
       "4"},
      {"render.panels", KeyType::List, "[\"start\", \"end\"]",
       "rounds (integers >= 0) and events: \"start\", \"success\", \"end\" or the behavior's (`bristle list`), "
       "each optionally shifted, \"first_close-5\" or \"part2+2\" (at most 1000 before); 1 .. 8 panels",
       "", "figure panels (a), (b), ... in order"},
      {"output.dir", KeyType::Text, "\"\" (= out/<name>/seed-<seed>)", "a folder path", "", "where a run writes"},
      {"output.trace", KeyType::Bool, "false", "true, false", "", "write trace.csv"},
      {"output.contacts", KeyType::Bool, "false", "true, false", "", "write contacts.csv"},
      {"output.frames", KeyType::Bool, "false", "true, false", "", "write frames/frame_NNNNNN.png"},
      {"output.figure", KeyType::Bool, "false", "true, false", "", "write figure.png from render.panels"},
      {"output.video", KeyType::Text, "\"\" (none)", "a file name ending in .mp4 or .gif", "",
       "write a video (needs ffmpeg; frames are written instead when it is missing)"},
  };
}

// Tables that may appear, and the keys of one listed robot.
const std::vector<std::string>& KnownTables() {
  static const std::vector<std::string> tables = {"behavior", "behavior.params", "room", "robot", "sensing", "radio",
                                                  "faults", "physics", "placement", "field", "render", "render.palette",
                                                  "output"};
  return tables;
}
const std::vector<std::string>& PoseKeys() {
  static const std::vector<std::string> keys = {"x", "y", "heading_deg"};
  return keys;
}

const KeySpec* FindKey(std::string_view path) {
  for (const KeySpec& spec : ScenarioKeys()) {
    if (spec.path == path) return &spec;
  }
  return nullptr;
}

std::vector<std::string> AllPaths() {
  std::vector<std::string> paths;
  for (const KeySpec& spec : ScenarioKeys()) {
    if (spec.path != "render.palette.NAME") paths.push_back(spec.path);
  }
  for (const std::string& name : PaletteNames()) paths.push_back("render.palette." + name);
  paths.emplace_back("placement.robots");
  return paths;
}

std::vector<std::string> SplitPath(std::string_view path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    parts.emplace_back(path.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start));
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return parts;
}

// ---- the loader ------------------------------------------------------------------------------

class Loader {
 public:
  Loader(std::string file, std::span<const Override> overrides) : m_file(std::move(file)), m_overrides(overrides) {}

  Scenario Load(std::string_view text) {
    try {
      m_root = toml::parse(text, m_file);
    } catch (const toml::parse_error& error) {
      const auto& begin = error.source().begin;
      throw Error(Where(m_file, static_cast<int>(begin.line), static_cast<int>(begin.column)), m_file,
                  static_cast<int>(begin.line), static_cast<int>(begin.column), "",
                  "malformed TOML: " + std::string(error.description()), "", "");
    }
    for (const Override& item : m_overrides) ApplyOverride(item);
    CheckUnknown(m_root, "");
    return Build();
  }

 private:
  static ScenarioError Error(const std::string& where, std::string file, int line, int column, std::string key,
                             std::string problem, std::string allowed, std::string suggestion) {
    return ScenarioError(where, std::move(file), line, column, std::move(key), std::move(problem), std::move(allowed),
                         std::move(suggestion));
  }

  SourceRef RefOf(const std::string& path, const toml::node* node) const {
    // A value inside a table given whole on the command line belongs to that option too.
    for (const auto& [key, origin] : m_overrideOrigin) {
      if (path == key || path.rfind(key + ".", 0) == 0 || path.rfind(key + "[", 0) == 0) return {origin, origin, 0, 0};
    }
    if (node != nullptr && node->source().begin.line > 0) {
      const int line = static_cast<int>(node->source().begin.line);
      const int column = static_cast<int>(node->source().begin.column);
      return {Where(m_file, line, column), m_file, line, column};
    }
    return {m_file, m_file, 0, 0};
  }

  ScenarioError ErrorAt(const std::string& path, const toml::node* node, std::string problem, std::string allowed = {},
                        std::string suggestion = {}) const {
    const SourceRef ref = RefOf(path, node);
    return Error(ref.where, ref.file, ref.line, ref.column, path, std::move(problem), std::move(allowed),
                 std::move(suggestion));
  }

  // Puts an override's value into the document at its key path, creating tables on the way.
  void ApplyOverride(const Override& item) {
    if (item.key.empty()) throw Error(item.origin, item.origin, 0, 0, "", "no key given", "key.path=value", "");
    toml::table parsed;
    try {
      parsed = toml::parse("value = " + item.value, item.origin);
    } catch (const toml::parse_error&) {
      // Not a TOML value: take it as text, so --set behavior.name=circle needs no quotes.
      parsed = toml::table{{"value", item.value}};
    }
    const std::vector<std::string> parts = SplitPath(item.key);
    toml::table* table = &m_root;
    std::string prefix;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      prefix += (prefix.empty() ? "" : ".") + parts[i];
      toml::node* next = table->get(parts[i]);
      if (next == nullptr) {
        table->insert(parts[i], toml::table{});
        next = table->get(parts[i]);
      }
      if (!next->is_table()) {
        throw Error(item.origin, item.origin, 0, 0, item.key, "cannot set a key inside '" + prefix + "', which is not a table",
                    "", "");
      }
      table = next->as_table();
    }
    if (parts.back().empty()) throw Error(item.origin, item.origin, 0, 0, item.key, "the key path ends with '.'", "", "");
    parsed["value"].node()->visit([&](auto&& value) { table->insert_or_assign(parts.back(), value); });
    m_overrideOrigin[item.key] = item.origin;
  }

  void CheckUnknown(const toml::table& table, const std::string& prefix) {
    for (auto&& [key, node] : table) {
      const std::string path = prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
      if (path == "behavior.params") {
        if (!node.is_table()) throw ErrorAt(path, &node, "must be a table, found " + NodeTypeWord(node), "a table of parameters");
        continue;  // checked against the behavior's own parameter list
      }
      if (path == "placement.robots") continue;  // checked when poses are read
      if (path == "render.palette") {
        if (!node.is_table()) {
          throw ErrorAt(path, &node, "must be a table of colours, found " + NodeTypeWord(node),
                        "a table such as render.palette.leader = \"#d62728\"");
        }
        for (auto&& [name, colour] : *node.as_table()) {
          const std::string entry = path + "." + std::string(name.str());
          const auto& names = PaletteNames();
          if (std::find(names.begin(), names.end(), name.str()) == names.end()) {
            throw ErrorAt(entry, &colour, "unknown palette name '" + std::string(name.str()) + "'", PaletteNameList(),
                          NearestKey(name.str(), names));
          }
        }
        continue;  // the colours are checked when the render settings are read
      }
      const bool is_table = std::find(KnownTables().begin(), KnownTables().end(), path) != KnownTables().end();
      if (is_table) {
        if (!node.is_table()) throw ErrorAt(path, &node, "must be a table, found " + NodeTypeWord(node), "a table");
        CheckUnknown(*node.as_table(), path);
        continue;
      }
      if (FindKey(path) != nullptr) continue;
      const std::vector<std::string> candidates = AllPaths();
      std::vector<std::string> with_tables = candidates;
      with_tables.insert(with_tables.end(), KnownTables().begin(), KnownTables().end());
      std::string suggestion = NearestKey(path, with_tables);
      if (suggestion.empty() && path.rfind("params.", 0) == 0) suggestion = "behavior." + path;
      throw ErrorAt(path, &node, "unknown key '" + path + "'", "see docs/scenarios.md or `bristle validate` output",
                    suggestion);
    }
  }

  const toml::node* Node(const std::string& path) const {
    const toml::node* node = &m_root;
    for (const std::string& part : SplitPath(path)) {
      if (!node->is_table()) return nullptr;
      node = node->as_table()->get(part);
      if (node == nullptr) return nullptr;
    }
    return node;
  }

  void Record(Scenario& scenario, const std::string& path, const toml::node* node) const {
    scenario.sources[path] = RefOf(path, node);
  }

  std::optional<std::int64_t> Int(Scenario& scenario, const std::string& path, std::int64_t lo, std::int64_t hi) const {
    const toml::node* node = Node(path);
    if (node == nullptr) return std::nullopt;
    Record(scenario, path, node);
    const auto value = node->value_exact<std::int64_t>();
    const std::string allowed = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (!value) throw ErrorAt(path, node, "must be an integer, found " + NodeTypeWord(*node), allowed);
    if (*value < lo || *value > hi) {
      throw ErrorAt(path, node, path + " = " + std::to_string(*value) + " is out of range", allowed);
    }
    return value;
  }

  std::optional<double> Real(Scenario& scenario, const std::string& path, double lo, double hi) const {
    const toml::node* node = Node(path);
    if (node == nullptr) return std::nullopt;
    Record(scenario, path, node);
    const std::string allowed = "a number in [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]";
    std::optional<double> value;
    if (const auto integer = node->value_exact<std::int64_t>()) value = static_cast<double>(*integer);
    if (const auto real = node->value_exact<double>()) value = *real;
    if (!value) throw ErrorAt(path, node, "must be a number, found " + NodeTypeWord(*node), allowed);
    if (!std::isfinite(*value) || *value < lo || *value > hi) {
      throw ErrorAt(path, node, path + " = " + FormatNumber(*value) + " is out of range", allowed);
    }
    return value;
  }

  std::optional<bool> Bool(Scenario& scenario, const std::string& path) const {
    const toml::node* node = Node(path);
    if (node == nullptr) return std::nullopt;
    Record(scenario, path, node);
    const auto value = node->value_exact<bool>();
    if (!value) throw ErrorAt(path, node, "must be a boolean, found " + NodeTypeWord(*node), "true or false");
    return value;
  }

  // An array of robot UIDs (>= 1); whether each names a robot is checked when the world is built.
  std::optional<std::vector<Uid>> UidList(Scenario& scenario, const std::string& path) const {
    const toml::node* node = Node(path);
    if (node == nullptr) return std::nullopt;
    Record(scenario, path, node);
    const std::string allowed = "an array of robot UIDs (integers >= 1), for example [3, 7]";
    const toml::array* items = node->as_array();
    if (items == nullptr) throw ErrorAt(path, node, "must be an array, found " + NodeTypeWord(*node), allowed);
    std::vector<Uid> uids;
    for (const toml::node& item : *items) {
      const auto value = item.value_exact<std::int64_t>();
      if (!value || *value < 1 || *value > kMaxRobots) throw ErrorAt(path, &item, "not a robot UID", allowed);
      uids.push_back(static_cast<Uid>(*value));
    }
    return uids;
  }

  std::optional<std::string> Text(Scenario& scenario, const std::string& path) const {
    const toml::node* node = Node(path);
    if (node == nullptr) return std::nullopt;
    Record(scenario, path, node);
    auto value = node->value_exact<std::string>();
    if (!value) throw ErrorAt(path, node, "must be a string, found " + NodeTypeWord(*node), "a quoted string");
    return value;
  }

  // A colour text "#rrggbb" or "#rrggbbaa" (what bristle::render::ParseColor reads).
  std::optional<std::string> Color(Scenario& scenario, const std::string& path) const {
    const toml::node* node = Node(path);
    if (node == nullptr) return std::nullopt;
    Record(scenario, path, node);
    auto value = node->value_exact<std::string>();
    if (!value) throw ErrorAt(path, node, "must be a colour string, found " + NodeTypeWord(*node), kColorForms);
    if (!IsColorText(*value)) {
      std::string shown = value->substr(0, 40);
      throw ErrorAt(path, node, "'" + shown + (value->size() > 40 ? "...'" : "'") + " is not a colour", kColorForms);
    }
    return value;
  }

  Scenario Build() {
    Scenario scenario;
    scenario.file = m_file;
    scenario.name = std::filesystem::path(m_file).stem().string();
    if (auto value = Text(scenario, "name")) {
      if (value->empty() || value->find_first_of("/\\") != std::string::npos) {
        throw ErrorAt("name", Node("name"), "name must be non-empty and contain no '/' (it names the output folder)");
      }
      scenario.name = *value;
    }
    if (auto value = Text(scenario, "description")) scenario.description = *value;

    ReadBehavior(scenario);
    ReadWorld(scenario);
    ReadPlacement(scenario);
    ReadField(scenario);
    ReadRender(scenario);
    ReadOutput(scenario);
    CheckWorld(scenario);
    return scenario;
  }

  void ReadBehavior(Scenario& scenario) {
    scenario.behavior = DefaultBehaviorName();
    if (auto value = Text(scenario, "behavior.name")) scenario.behavior = *value;
    const BehaviorEntry* entry = FindRegistered(scenario.behavior);
    const BehaviorInfo* info = entry != nullptr ? &entry->info : nullptr;
    std::vector<std::string> names;
    std::string allowed;
    for (const BehaviorEntry& registered : RegisteredBehaviors()) {
      names.push_back(registered.info.name);
      allowed += (allowed.empty() ? "" : ", ") + registered.info.name;
    }
    if (info == nullptr) {
      throw ErrorAt("behavior.name", Node("behavior.name"), "unknown behavior '" + scenario.behavior + "'", allowed,
                    NearestKey(scenario.behavior, names));
    }
    std::map<std::string, ParamValue, std::less<>> given;
    if (const toml::node* params = Node("behavior.params")) {
      for (auto&& [key, node] : *params->as_table()) {
        const std::string path = "behavior.params." + std::string(key.str());
        Record(scenario, path, &node);
        given[std::string(key.str())] = ToParam(path, node);
      }
    }
    try {
      scenario.params = ResolveParams(info->params, given);
    } catch (const ParamError& error) {
      const std::string path = "behavior.params." + error.Key();
      std::vector<std::string> known;
      for (const ParamSpec& spec : info->params) known.push_back(spec.name);
      const bool unknown = std::find(known.begin(), known.end(), error.Key()) == known.end();
      const toml::node* node = Node(path);
      throw ErrorAt(path, node != nullptr ? node : Node("behavior.name"),
                    std::string(error.what()) + " (behavior " + scenario.behavior + ")",
                    "",  // ResolveParams' message already lists the known parameters
                    unknown ? NearestKey(error.Key(), known) : "");
    }
  }

  ParamValue ToParam(const std::string& path, const toml::node& node) const {
    if (const auto value = node.value_exact<bool>()) return *value;
    if (const auto value = node.value_exact<std::int64_t>()) return *value;
    if (const auto value = node.value_exact<double>()) return *value;
    if (const auto value = node.value_exact<std::string>()) return *value;
    if (const toml::array* rows = node.as_array()) {
      ParamTable table;
      for (const toml::node& row : *rows) {
        const toml::array* cells = row.as_array();
        if (cells == nullptr) {
          throw ErrorAt(path, &row, "a table parameter must be an array of rows, each an array of numbers",
                        "[[1, 0.1, 0.0], [50, 0.05, 5.0]]");
        }
        std::vector<double> numbers;
        for (const toml::node& cell : *cells) {
          if (const auto integer = cell.value_exact<std::int64_t>()) {
            numbers.push_back(static_cast<double>(*integer));
          } else if (const auto real = cell.value_exact<double>()) {
            numbers.push_back(*real);
          } else {
            throw ErrorAt(path, &cell, "table cells must be numbers, found " + NodeTypeWord(cell), "numbers");
          }
        }
        table.push_back(std::move(numbers));
      }
      return table;
    }
    throw ErrorAt(path, &node, "unsupported value type " + NodeTypeWord(node),
                  "a boolean, integer, number, string or array of number rows");
  }

  void ReadWorld(Scenario& scenario) {
    WorldDef& world = scenario.world;
    constexpr double kBig = 1.0e9;
    constexpr std::int64_t kMaxSeed = std::numeric_limits<std::int64_t>::max();
    if (auto value = Int(scenario, "robots", 1, kMaxRobots)) scenario.robots = static_cast<int>(*value);
    if (auto value = Int(scenario, "rounds", 1, kMaxRounds)) scenario.rounds = *value;
    if (auto value = Int(scenario, "seed", 0, kMaxSeed)) world.seed = static_cast<std::uint64_t>(*value);
    scenario.placement_seed = world.seed;
    if (auto value = Int(scenario, "placement.seed", 0, kMaxSeed)) scenario.placement_seed = static_cast<std::uint64_t>(*value);
    if (auto value = Real(scenario, "room.size", 0.0, 1.0e4)) world.room_size = *value;
    if (auto value = Real(scenario, "robot.diameter", 0.0, kBig)) world.robot.diameter = *value;
    if (auto value = Real(scenario, "robot.max_step", 0.0, kBig)) world.robot.max_step = *value;
    if (auto value = Real(scenario, "robot.max_turn_deg", 0.0, 180.0)) world.robot.max_turn = *value / kDegreesPerRadian;
    if (auto value = Text(scenario, "sensing.noise")) {
      const std::vector<std::string> models{"gaussian", "lognormal", "outlier"};
      const auto found = std::find(models.begin(), models.end(), *value);
      if (found == models.end()) {
        throw ErrorAt("sensing.noise", Node("sensing.noise"), "unknown noise model '" + *value + "'",
                      "\"gaussian\", \"lognormal\" or \"outlier\"", NearestKey(*value, models));
      }
      world.sensing.noise = static_cast<NoiseKind>(found - models.begin());
    }
    if (auto value = Real(scenario, "sensing.outlier_fraction", 0.0, 1.0)) world.sensing.outlier_fraction = *value;
    if (auto value = Real(scenario, "sensing.outlier_max", 0.0, kBig)) world.sensing.outlier_max = *value;
    if (auto value = Int(scenario, "sensing.bits", 0, 32)) world.sensing.bits = static_cast<int>(*value);
    if (auto value = Int(scenario, "sensing.period", 1, 1000000)) world.sensing.period = static_cast<int>(*value);
    if (auto value = Int(scenario, "sensing.max_neighbors", 0, 10000000)) world.sensing.max_neighbors = static_cast<int>(*value);
    if (auto value = Real(scenario, "sensing.dropout", 0.0, 1.0)) world.sensing.dropout = *value;
    if (auto value = Real(scenario, "radio.loss", 0.0, 1.0)) world.radio.loss = *value;
    FaultDef& faults = world.faults;
    if (auto value = UidList(scenario, "faults.dead_sensors")) faults.dead_sensors = *value;
    if (auto value = Int(scenario, "faults.dead_sensor_round", 1, kMaxRounds)) faults.dead_sensor_round = *value;
    if (auto value = UidList(scenario, "faults.dead_radios")) faults.dead_radios = *value;
    if (auto value = Int(scenario, "faults.dead_radio_round", 1, kMaxRounds)) faults.dead_radio_round = *value;
    if (auto value = UidList(scenario, "faults.stuck")) faults.stuck = *value;
    if (auto value = Int(scenario, "faults.stuck_round", 1, kMaxRounds)) faults.stuck_round = *value;
    if (auto value = Real(scenario, "faults.speed_bias", 0.0, 10.0)) faults.speed_bias = *value;
    if (auto value = Real(scenario, "faults.turn_bias_deg", 0.0, 180.0)) faults.turn_bias = *value / kDegreesPerRadian;
    if (auto value = Real(scenario, "faults.speed_noise", 0.0, 10.0)) faults.speed_noise = *value;
    if (auto value = Real(scenario, "faults.turn_noise_deg", 0.0, 180.0)) faults.turn_noise = *value / kDegreesPerRadian;
    if (auto value = Real(scenario, "sensing.sigma", 0.0, kBig)) world.sensing.sigma = *value;
    if (auto value = Real(scenario, "sensing.range", 0.0, kBig)) world.sensing.range = *value;
    if (auto value = Real(scenario, "radio.range", 0.0, kBig)) world.radio.range = *value;
    if (auto value = Int(scenario, "radio.max_bytes", 0, static_cast<std::int64_t>(kMaxPayloadBytes))) {
      world.radio.max_bytes = static_cast<std::size_t>(*value);
    }
    if (auto value = Int(scenario, "threads", 1, 256)) world.threads = static_cast<int>(*value);
    if (auto value = Int(scenario, "physics.substeps", 1, 1000)) world.physics.substeps = static_cast<int>(*value);
    if (auto value = Int(scenario, "physics.velocity_iterations", 1, 100)) {
      world.physics.velocity_iterations = static_cast<int>(*value);
    }
    if (auto value = Int(scenario, "physics.position_iterations", 1, 100)) {
      world.physics.position_iterations = static_cast<int>(*value);
    }
    if (auto value = Real(scenario, "physics.drive_force", 0.0, 1.0e6)) world.physics.drive_force = *value;
    if (auto value = Real(scenario, "physics.drive_torque", 0.0, 1.0e6)) world.physics.drive_torque = *value;
    if (auto value = Real(scenario, "physics.ground_friction", 0.0, 1.0e3)) world.physics.ground_friction = *value;
    if (auto value = Real(scenario, "physics.contact_friction", 0.0, 10.0)) world.physics.contact_friction = *value;
    if (auto value = Bool(scenario, "physics.no_reverse")) world.physics.no_reverse = *value;
  }

  void ReadPlacement(Scenario& scenario) {
    const toml::node* node = Node("placement.robots");
    if (node == nullptr) return;
    Record(scenario, "placement.robots", node);
    const toml::array* rows = node->as_array();
    if (rows == nullptr || rows->empty()) {
      throw ErrorAt("placement.robots", node, "must be a non-empty array of tables [[placement.robots]]",
                    "[[placement.robots]] tables with x, y and heading_deg");
    }
    const double radius = scenario.world.robot.diameter / 2.0;
    const double size = scenario.world.room_size;
    for (std::size_t i = 0; i < rows->size(); ++i) {
      const std::string prefix = "placement.robots[" + std::to_string(i) + "]";
      const toml::node& row = *rows->get(i);
      const toml::table* table = row.as_table();
      if (table == nullptr) {
        throw ErrorAt(prefix, &row, "must be a table with x, y and heading_deg, found " + NodeTypeWord(row), "a table");
      }
      Pose pose;
      for (auto&& [key, value] : *table) {
        const std::string name(key.str());
        const std::string path = prefix + "." + name;
        if (std::find(PoseKeys().begin(), PoseKeys().end(), name) == PoseKeys().end()) {
          throw ErrorAt(path, &value, "unknown key '" + name + "' in a listed robot", "x, y, heading_deg",
                        NearestKey(name, PoseKeys()));
        }
        std::optional<double> number;
        if (const auto integer = value.value_exact<std::int64_t>()) number = static_cast<double>(*integer);
        if (const auto real = value.value_exact<double>()) number = *real;
        if (!number || !std::isfinite(*number)) {
          throw ErrorAt(path, &value, "must be a finite number, found " + NodeTypeWord(value), "a number");
        }
        if (name == "x") pose.x = *number;
        if (name == "y") pose.y = *number;
        if (name == "heading_deg") pose.heading = *number / kDegreesPerRadian;
      }
      for (const char* required : {"x", "y"}) {
        if (table->get(required) == nullptr) {
          throw ErrorAt(prefix, &row, std::string("a listed robot needs ") + required, "x, y (room units), heading_deg (degrees)");
        }
      }
      const std::string allowed = "inside the room: [" + FormatNumber(radius) + ", " + FormatNumber(size - radius) +
                                  "] (room.size minus the robot radius)";
      if (pose.x < radius || pose.x > size - radius) {
        throw ErrorAt(prefix + ".x", table->get("x"), "robot " + std::to_string(i + 1) + " x = " + FormatNumber(pose.x) +
                                                         " puts its body outside the room", allowed);
      }
      if (pose.y < radius || pose.y > size - radius) {
        throw ErrorAt(prefix + ".y", table->get("y"), "robot " + std::to_string(i + 1) + " y = " + FormatNumber(pose.y) +
                                                         " puts its body outside the room", allowed);
      }
      for (std::size_t j = 0; j < scenario.poses.size(); ++j) {
        const double distance = std::hypot(pose.x - scenario.poses[j].x, pose.y - scenario.poses[j].y);
        if (distance < scenario.world.robot.diameter) {
          throw ErrorAt(prefix, &row, "robot " + std::to_string(i + 1) + " overlaps robot " + std::to_string(j + 1) +
                                          " (centres " + FormatNumber(distance) + " apart)",
                        "centres at least robot.diameter = " + FormatNumber(scenario.world.robot.diameter) + " apart");
        }
      }
      scenario.poses.push_back(pose);
    }
    const int listed = static_cast<int>(scenario.poses.size());
    if (scenario.sources.count("robots") == 0) {
      scenario.robots = listed;
    } else if (scenario.robots != listed) {
      throw ErrorAt("robots", Node("robots"),
                    "robots = " + std::to_string(scenario.robots) + " but [[placement.robots]] lists " +
                        std::to_string(listed),
                    "the number of listed robots (" + std::to_string(listed) + "), or leave robots out");
    }
  }

  // The behavior's parameter `name` as a number, when it declares one.
  static std::optional<double> ParamNumber(const Scenario& scenario, std::string_view name) {
    if (!scenario.params.Has(name)) return std::nullopt;
    const ParamValue& value = scenario.params.Values().find(name)->second;
    if (const auto* real = std::get_if<double>(&value)) return *real;
    if (const auto* integer = std::get_if<std::int64_t>(&value)) return static_cast<double>(*integer);
    return std::nullopt;
  }

  void ReadField(Scenario& scenario) {
    // The behavior's registry entry says whether it needs the field and which ring it steers for.
    const BehaviorEntry* entry = FindRegistered(scenario.behavior);
    const FieldRule rule = entry != nullptr ? entry->field : FieldRule{};
    bool enabled = rule.enabled_by_default;
    if (auto value = Bool(scenario, "field.enabled")) enabled = *value;
    const double size = scenario.world.room_size;
    BeaconDef beacon;
    beacon.name = "P";
    beacon.x = size / 2.0;
    beacon.y = size / 2.0;
    // The ring drawn around P is the circle the behavior steers for; the field keys only
    // move or redraw it, so the default follows the behavior's parameters.
    if (rule.ring) rule.ring(scenario.params, beacon);
    if (auto value = Real(scenario, "field.x", 0.0, size)) beacon.x = *value;
    if (auto value = Real(scenario, "field.y", 0.0, size)) beacon.y = *value;
    if (auto value = Real(scenario, "field.radius", 0.0, size)) beacon.ring_radius = *value;
    if (auto value = Real(scenario, "field.band", 0.0, size)) beacon.ring_band = *value;
    if (const auto param = rule.radius_param.empty() ? std::nullopt : ParamNumber(scenario, rule.radius_param);
        param && scenario.sources.count("field.radius") != 0 && std::abs(*param - beacon.ring_radius) > 1e-12) {
      const std::string key = "behavior.params." + rule.radius_param;
      throw ErrorAt("field.radius", Node("field.radius"),
                    "field.radius = " + FormatNumber(beacon.ring_radius) + " differs from " + key + " = " +
                        FormatNumber(*param) + ", so the drawn circle would not be the one robots steer for",
                    "leave field.radius out (it follows " + key + ") or make them equal");
    }
    if (enabled) scenario.world.beacons.push_back(beacon);
  }

  void ReadRender(Scenario& scenario) {
    RenderSettings& render = scenario.render;
    if (auto value = Int(scenario, "render.width", 16, 8192)) render.width = static_cast<int>(*value);
    if (auto value = Int(scenario, "render.height", 16, 8192)) render.height = static_cast<int>(*value);
    if (auto value = Int(scenario, "render.every", 1, kMaxRounds)) render.every = *value;
    if (auto value = Int(scenario, "render.trail", 0, 100000)) render.trail = static_cast<int>(*value);
    if (auto value = Int(scenario, "render.fps", 1, 240)) render.fps = static_cast<int>(*value);
    if (auto value = Bool(scenario, "render.contact_rings")) render.contact_rings = *value;
    if (auto value = Int(scenario, "render.antialias", 1, 16)) {
      if (*value != 1 && *value != 4 && *value != 9 && *value != 16) {
        throw ErrorAt("render.antialias", Node("render.antialias"),
                      "render.antialias = " + std::to_string(*value) + " is not a square number of samples",
                      "1 (off), 4 (edge coverage), 9 (3 x 3) or 16 (4 x 4) samples per pixel");
      }
      render.antialias = static_cast<int>(*value);
    }
    if (auto value = Color(scenario, "render.background")) render.background = *value;
    for (const std::string& name : PaletteNames()) {
      const std::string path = "render.palette." + name;
      auto value = Color(scenario, path);
      if (!value) continue;
      if (name == "background") {
        if (scenario.sources.count("render.background") != 0) {
          throw ErrorAt(path, Node(path), "render.palette.background and render.background both set the background",
                        "set one of them (they are the same colour)");
        }
        render.background = *value;
      } else {
        render.palette[name] = *value;
      }
    }
    render.panels = {{PanelSpec::Kind::Start, 0, "start", 0}, {PanelSpec::Kind::End, 0, "end", 0}};
    const toml::node* node = Node("render.panels");
    if (node == nullptr) return;
    Record(scenario, "render.panels", node);
    const std::vector<FigureEvent> events = PanelEventsOf(scenario.behavior);
    std::vector<std::string> names;
    std::string listed;
    for (const FigureEvent& event : events) {
      names.push_back(event.name);
      listed += (listed.empty() ? "" : "; ") + event.name + " (" + event.doc + ")";
    }
    const std::string allowed = "1 .. 8 entries, each a round (integer >= 0) or an event of " + scenario.behavior +
                                ", optionally shifted by rounds (\"first_close-5\", \"part2+2\"): " + listed;
    const toml::array* items = node->as_array();
    if (items == nullptr || items->empty() || items->size() > 8) {
      throw ErrorAt("render.panels", node, "must be an array of 1 to 8 panels", allowed);
    }
    render.panels.clear();
    for (const toml::node& item : *items) {
      if (const auto round = item.value_exact<std::int64_t>(); round && *round >= 0) {
        render.panels.push_back({PanelSpec::Kind::Round, *round, "", 0});
        continue;
      }
      const auto word = item.value_exact<std::string>();
      if (!word) {
        throw ErrorAt("render.panels", &item, "a panel must be a round >= 0 or an event, found " + NodeTypeWord(item),
                      allowed);
      }
      PanelSpec panel = ParsePanelWord(item, *word, allowed);
      if (std::find(names.begin(), names.end(), panel.event) == names.end()) {
        throw ErrorAt("render.panels", &item, "unknown event '" + panel.event + "' for behavior " + scenario.behavior,
                      allowed, NearestKey(panel.event, names));
      }
      panel.kind = panel.event == "start"     ? PanelSpec::Kind::Start
                   : panel.event == "end"     ? PanelSpec::Kind::End
                   : panel.event == "success" ? PanelSpec::Kind::Success
                                              : PanelSpec::Kind::Event;
      if (panel.kind == PanelSpec::Kind::Start && panel.offset < 0) {
        throw ErrorAt("render.panels", &item, "'" + *word + "' is before the start of the run", allowed);
      }
      if (panel.kind == PanelSpec::Kind::End && panel.offset > 0) {
        throw ErrorAt("render.panels", &item, "'" + *word + "' is after the end of the run", allowed);
      }
      render.panels.push_back(std::move(panel));
    }
  }

  // "name", "name+N" or "name-N" (spaces allowed around the sign): the event's name and offset.
  PanelSpec ParsePanelWord(const toml::node& item, const std::string& word, const std::string& allowed) {
    PanelSpec panel;
    const std::size_t sign = word.find_first_of("+-");
    auto trim = [](const std::string& text) {
      const auto first = text.find_first_not_of(' ');
      const auto last = text.find_last_not_of(' ');
      return first == std::string::npos ? std::string() : text.substr(first, last - first + 1);
    };
    panel.event = trim(word.substr(0, sign));
    const bool name_ok = !panel.event.empty() && std::all_of(panel.event.begin(), panel.event.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
    });
    if (!name_ok) throw ErrorAt("render.panels", &item, "'" + word + "' is not a panel", allowed);
    if (sign == std::string::npos) return panel;
    const std::string digits = trim(word.substr(sign + 1));
    std::int64_t rounds = 0;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), rounds);
    const std::int64_t limit = word[sign] == '-' ? kMaxPanelLead : kMaxRounds;
    if (digits.empty() || error != std::errc() || end != digits.data() + digits.size() || rounds < 1 ||
        rounds > limit) {
      throw ErrorAt("render.panels", &item,
                    "'" + word + "': the shift must be a whole number of rounds, 1 .. " + std::to_string(limit) +
                        (word[sign] == '-' ? " before the event" : " after it"),
                    allowed);
    }
    panel.offset = word[sign] == '-' ? -rounds : rounds;
    return panel;
  }

  void ReadOutput(Scenario& scenario) {
    OutputSettings& output = scenario.output;
    if (auto value = Text(scenario, "output.dir")) output.dir = *value;
    if (auto value = Bool(scenario, "output.trace")) output.trace = *value;
    if (auto value = Bool(scenario, "output.contacts")) output.contacts = *value;
    if (auto value = Bool(scenario, "output.frames")) output.frames = *value;
    if (auto value = Bool(scenario, "output.figure")) output.figure = *value;
    if (auto value = Text(scenario, "output.video")) {
      const std::string extension = std::filesystem::path(*value).extension().string();
      if (!value->empty() && extension != ".mp4" && extension != ".gif") {
        throw ErrorAt("output.video", Node("output.video"), "video '" + *value + "' must end in .mp4 or .gif",
                      "a file name ending in .mp4 or .gif");
      }
      output.video = *value;
    }
  }

  void CheckWorld(const Scenario& scenario) const {
    try {
      Validate(scenario.world);
    } catch (const DefinitionError& error) {
      std::string key = error.Key();
      // The engine names the field beacon by index; the file calls it field.*.
      if (key.rfind("beacons[0].", 0) == 0) key = "field." + key.substr(11);
      if (key == "field.ring_radius") key = "field.radius";
      if (key == "field.ring_band") key = "field.band";
      throw ErrorAt(key, Node(key), error.what());
    }
    // A necessary condition only (the placement itself is the final word): n discs with the
    // placement's 1% gap must fit in the room area at the densest packing.
    if (scenario.poses.empty()) {
      const double spaced = scenario.world.robot.diameter * 1.01;
      const double free_side = scenario.world.room_size - 0.02 * scenario.world.robot.diameter;
      const double needed = static_cast<double>(scenario.robots) * std::numbers::pi * spaced * spaced / 4.0;
      const double available = kHexPackingDensity * free_side * free_side;
      if (needed > available) {
        const auto most = static_cast<long long>(available / (std::numbers::pi * spaced * spaced / 4.0));
        throw ErrorAt("robots", Node("robots"),
                      "robots = " + std::to_string(scenario.robots) + " cannot fit in a " +
                          FormatNumber(scenario.world.room_size) + " x " + FormatNumber(scenario.world.room_size) +
                          " room with robot.diameter = " + FormatNumber(scenario.world.robot.diameter),
                      "at most about " + std::to_string(most) + " robots (densest packing); fewer in practice");
      }
    }
  }

  std::string m_file;
  std::span<const Override> m_overrides;
  toml::table m_root;
  std::map<std::string, std::string> m_overrideOrigin;
};

// ---- resolved output -------------------------------------------------------------------------

toml::array ParamArray(const ParamTable& table) {
  toml::array rows;
  for (const auto& row : table) {
    toml::array cells;
    for (const double cell : row) cells.push_back(cell);
    rows.push_back(std::move(cells));
  }
  return rows;
}

std::string NoiseName(NoiseKind kind) {
  switch (kind) {
    case NoiseKind::Gaussian: return "gaussian";
    case NoiseKind::LogNormal: return "lognormal";
    case NoiseKind::Outlier: return "outlier";
  }
  return "gaussian";
}

toml::array UidArray(const std::vector<Uid>& uids) {
  toml::array out;
  for (const Uid uid : uids) out.push_back(static_cast<std::int64_t>(uid));
  return out;
}

toml::table ResolvedTable(const Scenario& s) {
  const WorldDef& w = s.world;
  toml::table params;
  // Not a structured binding: clang before 16 (clang-tidy 14) cannot capture one in a lambda.
  for (const auto& entry : s.params.Values()) {
    const auto& name = entry.first;
    std::visit(
        [&](const auto& typed) {
          using T = std::decay_t<decltype(typed)>;
          if constexpr (std::is_same_v<T, ParamTable>) {
            params.insert(name, ParamArray(typed));
          } else {
            params.insert(name, typed);
          }
        },
        entry.second);
  }
  toml::array panels;
  for (const PanelSpec& panel : s.render.panels) {
    if (panel.kind == PanelSpec::Kind::Round) {
      panels.push_back(panel.round);
    } else {
      panels.push_back(PanelText(panel));
    }
  }
  toml::table palette;
  for (const auto& [name, colour] : s.render.palette) palette.insert(name, colour);
  const BeaconDef* field = nullptr;
  for (const BeaconDef& beacon : w.beacons) {
    if (beacon.name == "P") field = &beacon;
  }
  toml::table field_table{{"enabled", field != nullptr}};
  if (field != nullptr) {
    field_table.insert("x", field->x);
    field_table.insert("y", field->y);
    field_table.insert("radius", field->ring_radius);
    field_table.insert("band", field->ring_band);
  }
  toml::table placement{{"seed", static_cast<std::int64_t>(s.placement_seed)}};
  if (!s.poses.empty()) {
    toml::array robots;
    for (const Pose& pose : s.poses) {
      robots.push_back(toml::table{{"x", pose.x}, {"y", pose.y}, {"heading_deg", pose.heading * kDegreesPerRadian}});
    }
    placement.insert("robots", std::move(robots));
  }
  return toml::table{
      {"name", s.name},
      {"description", s.description},
      {"robots", s.robots},
      {"rounds", s.rounds},
      {"seed", static_cast<std::int64_t>(w.seed)},
      {"threads", w.threads},
      {"behavior", toml::table{{"name", s.behavior}, {"params", std::move(params)}}},
      {"room", toml::table{{"size", w.room_size}}},
      {"robot", toml::table{{"diameter", w.robot.diameter},
                            {"max_step", w.robot.max_step},
                            {"max_turn_deg", w.robot.max_turn * kDegreesPerRadian}}},
      {"sensing", toml::table{{"noise", NoiseName(w.sensing.noise)},
                              {"sigma", w.sensing.sigma},
                              {"range", w.sensing.range},
                              {"outlier_fraction", w.sensing.outlier_fraction},
                              {"outlier_max", w.sensing.outlier_max},
                              {"bits", w.sensing.bits},
                              {"period", w.sensing.period},
                              {"max_neighbors", w.sensing.max_neighbors},
                              {"dropout", w.sensing.dropout}}},
      {"radio", toml::table{{"range", w.radio.range},
                            {"max_bytes", static_cast<std::int64_t>(w.radio.max_bytes)},
                            {"loss", w.radio.loss}}},
      {"faults", toml::table{{"dead_sensors", UidArray(w.faults.dead_sensors)},
                             {"dead_sensor_round", w.faults.dead_sensor_round},
                             {"dead_radios", UidArray(w.faults.dead_radios)},
                             {"dead_radio_round", w.faults.dead_radio_round},
                             {"stuck", UidArray(w.faults.stuck)},
                             {"stuck_round", w.faults.stuck_round},
                             {"speed_bias", w.faults.speed_bias},
                             {"turn_bias_deg", w.faults.turn_bias * kDegreesPerRadian},
                             {"speed_noise", w.faults.speed_noise},
                             {"turn_noise_deg", w.faults.turn_noise * kDegreesPerRadian}}},
      {"physics", toml::table{{"substeps", w.physics.substeps},
                              {"velocity_iterations", w.physics.velocity_iterations},
                              {"position_iterations", w.physics.position_iterations},
                              {"drive_force", w.physics.drive_force},
                              {"drive_torque", w.physics.drive_torque},
                              {"ground_friction", w.physics.ground_friction},
                              {"contact_friction", w.physics.contact_friction},
                              {"no_reverse", w.physics.no_reverse}}},
      {"placement", std::move(placement)},
      {"field", std::move(field_table)},
      {"render", toml::table{{"width", s.render.width},
                             {"height", s.render.height},
                             {"every", s.render.every},
                             {"trail", s.render.trail},
                             {"fps", s.render.fps},
                             {"panels", std::move(panels)},
                             {"background", s.render.background},
                             {"antialias", s.render.antialias},
                             {"contact_rings", s.render.contact_rings},
                             {"palette", std::move(palette)}}},
      {"output", toml::table{{"dir", s.output.dir},
                             {"trace", s.output.trace},
                             {"contacts", s.output.contacts},
                             {"frames", s.output.frames},
                             {"figure", s.output.figure},
                             {"video", s.output.video}}},
  };
}

// A small TOML writer: toml++'s formatter prints doubles with 17 digits (0.10000000000000001)
// in this build, which makes `bristle validate` hard to read; shortest round-trip digits are exact too.
std::string TomlNumber(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  std::string text(buffer, result.ptr);
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
  return text;
}

std::string TomlString(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned>(c));
      out += escaped;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string TomlKey(std::string_view key) {
  const bool bare = !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-';
  });
  return bare ? std::string(key) : TomlString(std::string(key));
}

std::string TomlInline(const toml::node& node) {
  if (const auto* v = node.as_string()) return TomlString(v->get());
  if (const auto* v = node.as_integer()) return std::to_string(v->get());
  if (const auto* v = node.as_floating_point()) return TomlNumber(v->get());
  if (const auto* v = node.as_boolean()) return v->get() ? "true" : "false";
  if (const auto* array = node.as_array()) {
    std::string out = "[";
    for (std::size_t i = 0; i < array->size(); ++i) out += (i > 0 ? ", " : "") + TomlInline(*array->get(i));
    return out + "]";
  }
  if (const auto* table = node.as_table()) {
    std::string out = "{";
    bool first = true;
    for (auto&& [key, value] : *table) {
      out += (first ? " " : ", ") + TomlKey(key.str()) + " = " + TomlInline(value);
      first = false;
    }
    return out + (first ? "}" : " }");
  }
  return "\"\"";
}

bool IsTableArray(const toml::node& node) {
  const toml::array* array = node.as_array();
  return array != nullptr && !array->empty() && array->is_array_of_tables();
}

void EmitTable(const toml::table& table, const std::string& prefix, std::string& out) {
  for (auto&& [key, value] : table) {
    if (value.is_table() || IsTableArray(value)) continue;
    out += TomlKey(key.str()) + " = " + TomlInline(value) + "\n";
  }
  for (auto&& [key, value] : table) {
    const std::string path = prefix.empty() ? TomlKey(key.str()) : prefix + "." + TomlKey(key.str());
    if (const toml::table* sub = value.as_table()) {
      out += "\n[" + path + "]\n";
      EmitTable(*sub, path, out);
    } else if (IsTableArray(value)) {
      for (const toml::node& item : *value.as_array()) {
        out += "\n[[" + path + "]]\n";
        EmitTable(*item.as_table(), path, out);
      }
    }
  }
}

}  // namespace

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
  return ScenarioError(ref.where, ref.file, ref.line, ref.column, std::string(key), std::move(problem), std::move(allowed),
                       "");
}

std::vector<FigureEvent> PanelEventsOf(std::string_view behavior) {
  // Every run has a start, an end and a success report; the behavior's evaluator adds its own events.
  std::vector<FigureEvent> events = {
      {"start", "the initial placement (round 0)"},
      {"end", "the last round run"},
      {"success", "the round the success criterion was first reported"},
  };
  for (FigureEvent& event : FigureEventsOf(behavior)) events.push_back(std::move(event));
  return events;
}

std::string PanelText(const PanelSpec& panel) {
  if (panel.kind == PanelSpec::Kind::Round) return std::to_string(panel.round);
  if (panel.offset == 0) return panel.event;
  return panel.event + (panel.offset > 0 ? "+" : "-") + std::to_string(std::abs(panel.offset));
}

Override ParseSetOption(std::string_view text) {
  const std::string origin = "--set " + std::string(text);
  const std::size_t equals = text.find('=');
  if (equals == std::string_view::npos || equals == 0) {
    throw ScenarioError(origin, origin, 0, 0, "", "expected key.path=value", "for example --set sensing.sigma=0.05", "");
  }
  auto trim = [](std::string_view part) {
    while (!part.empty() && part.front() == ' ') part.remove_prefix(1);
    while (!part.empty() && part.back() == ' ') part.remove_suffix(1);
    return std::string(part);
  };
  return {trim(text.substr(0, equals)), trim(text.substr(equals + 1)), origin};
}

std::span<const KeySpec> ScenarioKeys() {
  static const std::vector<KeySpec> keys = MakeKeys();
  return keys;
}

Scenario ParseScenario(std::string_view text, std::string_view file_name, std::span<const Override> overrides) {
  const std::string file(file_name);
  if (text.size() > kMaxScenarioBytes) {
    throw ScenarioError(file, file, 0, 0, "", SizeProblem("the scenario is", text.size()),
                        "at most " + std::to_string(kMaxScenarioBytes) + " bytes", "");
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
  return Loader(std::string(file_name), overrides).Load(text);
}

Scenario LoadScenarioFile(const std::filesystem::path& file, std::span<const Override> overrides) {
  std::ifstream in(file, std::ios::binary);
  if (!in || std::filesystem::is_directory(file)) {
    throw ScenarioError(file.string(), file.string(), 0, 0, "", "cannot read the scenario file", "", "");
  }
  // Read at most one byte past the cap, so a huge (or endless) file is refused without reading it all.
  std::string text(kMaxScenarioBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxScenarioBytes) {
    std::error_code error;
    const std::uintmax_t size = std::filesystem::file_size(file, error);
    throw ScenarioError(file.string(), file.string(), 0, 0, "",
                        error ? std::string("the scenario file is too large")
                              : SizeProblem("the scenario file is", static_cast<std::size_t>(size)),
                        "at most " + std::to_string(kMaxScenarioBytes) + " bytes", "");
  }
  return ParseScenario(text, file.string(), overrides);
}

std::string ResolvedToml(const Scenario& scenario) {
  std::string out;
  EmitTable(ResolvedTable(scenario), "", out);
  return out;
}

std::string ResolvedJson(const Scenario& scenario) {
  std::ostringstream out;
  out << toml::json_formatter{ResolvedTable(scenario)};
  return out.str();
}

namespace {

std::filesystem::path& PackageDataDir() {
  static std::filesystem::path dir;
  return dir;
}

// Whether `path` lies inside the folder `dir` (both absolute, lexically normal).
bool IsInside(const std::filesystem::path& path, const std::filesystem::path& dir) {
  const std::filesystem::path relative = path.lexically_normal().lexically_relative(dir.lexically_normal());
  return !relative.empty() && *relative.begin() != "..";
}

}  // namespace

void SetPackageDataDir(const std::filesystem::path& dir) { PackageDataDir() = dir; }

std::filesystem::path ShippedScenarioDir() {
  if (const char* dir = std::getenv("BRISTLE_SCENARIOS"); dir != nullptr && dir[0] != '\0') return dir;
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  // An installed program: <prefix>/bin/NAME reads <prefix>/share/bristle/scenarios.
  std::filesystem::path installed;
  if (!error) {
    std::filesystem::path prefix = exe.parent_path();
    for (const auto& part : std::filesystem::path(BRISTLE_INSTALL_BINDIR)) {
      (void)part;
      prefix = prefix.parent_path();
    }
    installed = prefix / BRISTLE_INSTALL_DATADIR / "bristle" / "scenarios";
    std::error_code missing;
    if (std::filesystem::is_directory(installed, missing)) return installed;
  }
  // A program in Bristle's own build tree reads the sources' folder.
  if (!error && IsInside(exe, BRISTLE_BUILD_DIR)) return BRISTLE_SCENARIO_DIR;
  // A downstream program that is not installed: the installed Bristle package it was built against.
  if (!PackageDataDir().empty()) return PackageDataDir() / "scenarios";
  // Code of this build loaded by another program (the Python module under python3): the sources'.
  std::error_code missing;
  if (std::filesystem::is_directory(BRISTLE_SCENARIO_DIR, missing)) return BRISTLE_SCENARIO_DIR;
  return installed;
}

std::optional<std::filesystem::path> FindScenarioFile(std::string_view name_or_path) {
  const std::filesystem::path given(name_or_path);
  std::error_code error;
  if (std::filesystem::is_regular_file(given, error)) return given;
  if (given.has_parent_path()) return std::nullopt;
  for (const std::filesystem::path& candidate :
       {ShippedScenarioDir() / given, ShippedScenarioDir() / (std::string(name_or_path) + ".toml")}) {
    if (std::filesystem::is_regular_file(candidate, error)) return candidate;
  }
  return std::nullopt;
}

std::span<const std::string> PaletteNames() {
  static const std::vector<std::string> names = MakePaletteNames();
  return names;
}

bool IsColorText(std::string_view text) {
  if ((text.size() != 7 && text.size() != 9) || text[0] != '#') return false;
  return std::all_of(text.begin() + 1, text.end(), [](char c) { return std::isxdigit(static_cast<unsigned char>(c)) != 0; });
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
