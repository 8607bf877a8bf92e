// SPDX-License-Identifier: MIT
// Fuzz target: the `bristle` command line (CLI11 options, --set parsing, option values checked
// as scenario keys). The input is NUL separated arguments. Subcommands that write files or run
// simulations (run, figures, sweep, ...) are replaced by `validate`, which parses the same
// options and loads and places the scenario, but writes nothing. Any exit code is fine (0, 2);
// a crash, an escaping exception or a sanitizer report is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "bristle/cli/main.h"

namespace {

constexpr std::size_t kMaxArgs = 32;

bool ReadOnly(std::string_view word) { return word == "validate" || word == "list" || word == "--help" || word == "--version"; }

void CheckOne(std::string_view data) {
  std::vector<std::string> words{"bristle"};
  while (!data.empty() && words.size() < kMaxArgs) {
    const std::size_t end = data.find('\0');
    words.emplace_back(data.substr(0, end));
    data = end == std::string_view::npos ? std::string_view() : data.substr(end + 1);
  }
  if (words.size() < 2 || !ReadOnly(words[1])) words.insert(words.begin() + 1, "validate");
  std::vector<char*> argv;
  for (std::string& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);
  bristle::cli::Main(static_cast<int>(words.size()), argv.data());
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
  (void)argc;
  (void)argv;
  // The CLI prints help, lists and resolved scenarios: keep the fuzzer's terminal readable.
  if (std::freopen("/dev/null", "w", stdout) == nullptr) return 1;
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  CheckOne(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
