// SPDX-License-Identifier: MIT
// A uniform bucket grid over the room for range queries (sensing, radio, placement).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace bristle::detail {

/// Points bucketed into square cells of at least `cell` room units; rebuilt when points move.
class UniformGrid {
 public:
  /// Sets up cells covering [0, room] x [0, room]; cells are never smaller than `cell`,
  /// and at most about 4 million of them exist (larger cells beyond that).
  void Reset(double room, double cell) {
    m_cell = std::max(cell, room / 2048.0);
    m_side = std::max(1, static_cast<int>(std::ceil(room / m_cell)));
    m_start.assign(static_cast<std::size_t>(m_side) * static_cast<std::size_t>(m_side) + 1, 0);
  }

  /// Buckets points (x[i], y[i]); indices keep ascending order inside each cell.
  void Build(const std::vector<double>& x, const std::vector<double>& y) {
    const std::size_t count = x.size();
    m_cellOf.resize(count);
    std::fill(m_start.begin(), m_start.end(), 0U);
    for (std::size_t i = 0; i < count; ++i) {
      m_cellOf[i] = CellIndex(x[i], y[i]);
      ++m_start[m_cellOf[i] + 1];
    }
    for (std::size_t c = 1; c < m_start.size(); ++c) m_start[c] += m_start[c - 1];
    m_items.resize(count);
    m_itemX.resize(count);
    m_itemY.resize(count);
    m_fill.assign(m_start.begin(), m_start.end() - 1);
    for (std::size_t i = 0; i < count; ++i) {
      const std::uint32_t slot = m_fill[m_cellOf[i]]++;
      m_items[slot] = static_cast<std::uint32_t>(i);
      m_itemX[slot] = x[i];
      m_itemY[slot] = y[i];
    }
  }

  /// Calls visit(index, px, py) for every bucketed point in cells within `radius` of (x, y) (a
  /// superset of the disc), with the point's coordinates as Build was given them. Cells of one row
  /// are adjacent in the bucket order, so each row is one contiguous range of indices and of the
  /// grid's own coordinate copies: no scattered load per point.
  template <class Visit>
  void ForEachNear(double x, double y, double radius, Visit&& visit) const {
    const auto [cx0, cx1, cy0, cy1] = CellsNear(x, y, radius);
    for (int cy = cy0; cy <= cy1; ++cy) {
      const std::size_t row = static_cast<std::size_t>(cy) * static_cast<std::size_t>(m_side);
      const std::uint32_t first = m_start[row + static_cast<std::size_t>(cx0)];
      const std::uint32_t last = m_start[row + static_cast<std::size_t>(cx1) + 1];
      for (std::uint32_t k = first; k < last; ++k) visit(m_items[k], m_itemX[k], m_itemY[k]);
    }
  }

  /// Inserts one point incrementally (placement); Build() discards incremental points.
  void Insert(std::uint32_t index, double x, double y) {
    if (m_dynamic.empty()) m_dynamic.resize(m_start.size() - 1);
    m_dynamic[CellIndex(x, y)].push_back(index);
  }

  /// Like ForEachNear, over incrementally inserted points.
  template <class Visit>
  void ForEachInsertedNear(double x, double y, double radius, Visit&& visit) const {
    if (m_dynamic.empty()) return;
    const auto [cx0, cx1, cy0, cy1] = CellsNear(x, y, radius);
    for (int cy = cy0; cy <= cy1; ++cy) {
      for (int cx = cx0; cx <= cx1; ++cx) {
        for (std::uint32_t index : m_dynamic[static_cast<std::size_t>(cy) * static_cast<std::size_t>(m_side) +
                                             static_cast<std::size_t>(cx)]) {
          visit(index);
        }
      }
    }
  }

 private:
  int Clamp(int c) const { return std::clamp(c, 0, m_side - 1); }
  struct CellSpan {
    int x0, x1, y0, y1;  // first and last cell column and row
  };
  // The cells within `radius` of (x, y), clamped to the grid.
  CellSpan CellsNear(double x, double y, double radius) const {
    return {Clamp(static_cast<int>(std::floor((x - radius) / m_cell))),
            Clamp(static_cast<int>(std::floor((x + radius) / m_cell))),
            Clamp(static_cast<int>(std::floor((y - radius) / m_cell))),
            Clamp(static_cast<int>(std::floor((y + radius) / m_cell)))};
  }
  std::size_t CellIndex(double x, double y) const {
    const int cx = Clamp(static_cast<int>(std::floor(x / m_cell)));
    const int cy = Clamp(static_cast<int>(std::floor(y / m_cell)));
    return static_cast<std::size_t>(cy) * static_cast<std::size_t>(m_side) + static_cast<std::size_t>(cx);
  }

  double m_cell = 1.0;
  int m_side = 1;
  std::vector<std::uint32_t> m_start;
  std::vector<std::uint32_t> m_fill;
  std::vector<std::uint32_t> m_items;
  std::vector<double> m_itemX;  // x of m_items[k]
  std::vector<double> m_itemY;  // y of m_items[k]
  std::vector<std::size_t> m_cellOf;
  std::vector<std::vector<std::uint32_t>> m_dynamic;
};

}  // namespace bristle::detail
