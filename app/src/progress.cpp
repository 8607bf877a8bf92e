// SPDX-License-Identifier: MIT
#include "progress.h"

#include <unistd.h>

#include <fmt/format.h>
#include <cstdio>

namespace bristle::app {

bool StderrIsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

ProgressBar::ProgressBar(std::string label, std::int64_t total, bool enabled)
    : m_label(std::move(label)),
      m_total(total),
      m_enabled(enabled),
      m_start(std::chrono::steady_clock::now()),
      m_last(m_start) {}

void ProgressBar::OnRound(const World& world) {
  if (!m_enabled) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - m_last < std::chrono::milliseconds(100)) return;
  m_last = now;
  Draw(world.Round(), false);
}

void ProgressBar::OnFinish(const World& world) {
  if (!m_enabled) return;
  Draw(world.Round(), true);
}

void ProgressBar::Draw(std::int64_t done, bool final) {
  constexpr int kWidth = 30;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
  const double fraction = m_total > 0 ? static_cast<double>(done) / static_cast<double>(m_total) : 1.0;
  const int filled = static_cast<int>(fraction * kWidth);
  std::string bar(static_cast<std::size_t>(kWidth), ' ');
  for (int i = 0; i < filled && i < kWidth; ++i) bar[static_cast<std::size_t>(i)] = '=';
  if (filled < kWidth) bar[static_cast<std::size_t>(filled)] = '>';
  const double rate = seconds > 0.0 ? static_cast<double>(done) / seconds : 0.0;
  const std::string eta = final        ? fmt::format("done in {:.1f} s", seconds)
                          : rate > 0.0 ? fmt::format("ETA {:.0f} s", static_cast<double>(m_total - done) / rate)
                                       : std::string("ETA --");
  // \r and clear-to-end redraw one line; the final draw ends it.
  fmt::print(stderr, "\r{} [{}] {}/{} rounds  {:.0f} rounds/s  {}\x1b[K{}", m_label, bar, done, m_total, rate, eta,
             final ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace bristle::app
