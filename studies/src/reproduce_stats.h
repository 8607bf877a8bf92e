// SPDX-License-Identifier: MIT
// The statistics of `bristle reproduce`: counts over the runs of one finished sweep that match a noise
// level, an n and axis values, sigma50 from them, paired tests, and how each is written in the report.
#pragma once

#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bristle/studies/sweep.h"
#include "bristle/studies/sweep_plot.h"
#include "reproduce_plan.h"

namespace bristle::reproduce {

/// A sweep of the plan with its runs.
struct Finished {
  Job job;               ///< what was asked for
  SweepPlan plan;        ///< its expanded grid
  SweepResult result;    ///< its records, per plan index
  double seconds = 0.0;  ///< wall time of the sweep (s)
  PlotResult plots;      ///< its PNG plots
};

/// The finished sweeps by Job::id.
using FinishedSweeps = std::map<std::string, Finished>;

/// Counts over the runs of one sweep that match a noise level, an n and axis values.
struct Count {
  std::int64_t successes = 0;
  std::int64_t runs = 0;
  double metric_sum = 0.0;
  int metric_runs = 0;
  std::vector<std::optional<bool>> by_seed;  // outcome per seed offset from Job::seeds.first, for paired comparisons
  double Rate() const { return runs > 0 ? static_cast<double>(successes) / static_cast<double>(runs) : NAN; }
  double Metric() const { return metric_runs > 0 ? metric_sum / metric_runs : NAN; }
};

/// Axis values a cell must have: {key, value} pairs.
using AxisMatch = std::vector<std::pair<std::string, std::string>>;

/// True when `cell` of `plan` is at `noise` and `robots` (nullopt = any) with the axis values `axes`.
bool CellMatches(const SweepPlan& plan, const SweepCell& cell, std::optional<double> noise, std::optional<int> robots,
                 const AxisMatch& axes);

/// The runs of `done` at `noise` and `robots` (nullopt = any) with `axes`, and the mean of `metric` ("" = none).
Count Query(const Finished& done, std::optional<double> noise, std::optional<int> robots, const AxisMatch& axes,
            const std::string& metric);

/// sigma50 over the sweep's noise grid of the runs at `robots` (nullopt = any) with `axes`.
Sigma50 SigmaOf(const Finished& done, std::optional<int> robots, const AxisMatch& axes);

/// `value` with `digits` significant digits, "n/a" when not finite.
std::string Num(double value, int digits = 3);

/// "s/n = rate [low, high]" with the Wilson 95% interval.
std::string RateText(const Count& count);

/// sigma50 with its interval, or what its note says; `top` is the highest sigma tested.
std::string SigmaText(const Sigma50& sigma, double top);

/// sigma50 as a number for comparisons: "above range" counts as `top`, "below range" as 0.
double SigmaValue(const Sigma50& sigma, double top);

/// "first only / second only (p = ...)": the discordant seeds of two counts with an exact McNemar p-value.
std::string PairedText(const Count& first, const Count& second);

/// "**holds**", "**partly holds**" or "**does not hold**".
const char* Verdict(bool holds, bool partly = false);

}  // namespace bristle::reproduce
