#include "pipes/montage.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <map>

#include "pipes/label_font.h"

namespace sw::pipes {

namespace {

// Cells of the unfolded cross: (column, row) for normals +z, +x, -x, +y, -y, -z.
int classOf(const glm::dvec3& normal) {
  const glm::dvec3 a = glm::abs(normal);
  if (a.z >= a.x && a.z >= a.y) return normal.z > 0 ? 0 : 5;
  if (a.x >= a.y) return normal.x > 0 ? 1 : 2;
  return normal.y > 0 ? 3 : 4;
}
constexpr std::array<std::array<int, 2>, 6> kCell{{{1, 1}, {0, 1}, {2, 1}, {1, 2}, {1, 0}, {3, 1}}};
constexpr int kGap = 2;

struct Block {
  std::vector<size_t> tiles;
  std::vector<int> column, row;  // of each tile inside the block
  std::vector<int> columnWidth, rowHeight;
  int width = 0, height = 0;
};

}  // namespace

Image montage(const std::vector<MontageTile>& tiles, const MontageStyle& style) {
  std::array<Block, 6> blocks;
  for (size_t t = 0; t < tiles.size(); ++t)
    blocks[static_cast<size_t>(classOf(tiles[t].normalRoom))].tiles.push_back(t);
  for (Block& b : blocks) {
    if (b.tiles.empty()) continue;
    // Tile rows by height along up (top first), columns by position along right, to the cm.
    std::map<long, int> rows, columns;
    const MontageTile& first = tiles[b.tiles.front()];
    for (size_t t : b.tiles) {
      rows[-std::lround(glm::dot(tiles[t].centreRoom, first.upRoom) * 100.0)] = 0;
      columns[std::lround(glm::dot(tiles[t].centreRoom, first.rightRoom) * 100.0)] = 0;
    }
    int i = 0;
    for (auto& [key, index] : rows) index = i++;
    i = 0;
    for (auto& [key, index] : columns) index = i++;
    b.rowHeight.assign(rows.size(), 0);
    b.columnWidth.assign(columns.size(), 0);
    for (size_t t : b.tiles) {
      const int r = rows[-std::lround(glm::dot(tiles[t].centreRoom, first.upRoom) * 100.0)];
      const int c = columns[std::lround(glm::dot(tiles[t].centreRoom, first.rightRoom) * 100.0)];
      b.row.push_back(r);
      b.column.push_back(c);
      b.rowHeight[static_cast<size_t>(r)] =
          std::max(b.rowHeight[static_cast<size_t>(r)], tiles[t].image->height());
      b.columnWidth[static_cast<size_t>(c)] =
          std::max(b.columnWidth[static_cast<size_t>(c)], tiles[t].image->width());
    }
    for (int w : b.columnWidth) b.width += w;
    for (int h : b.rowHeight) b.height += h;
  }
  // The cross: column widths and row heights of the 4 x 3 grid of blocks.
  std::array<int, 4> gridWidth{};
  std::array<int, 3> gridHeight{};
  for (size_t c = 0; c < 6; ++c) {
    const auto [gx, gy] = kCell[c];
    gridWidth[static_cast<size_t>(gx)] =
        std::max(gridWidth[static_cast<size_t>(gx)], blocks[c].width);
    gridHeight[static_cast<size_t>(gy)] =
        std::max(gridHeight[static_cast<size_t>(gy)], blocks[c].height);
  }
  std::array<int, 5> x0{};
  std::array<int, 4> y0{};
  for (size_t i = 0; i < 4; ++i) x0[i + 1] = x0[i] + gridWidth[i] + (gridWidth[i] > 0 ? kGap : 0);
  for (size_t i = 0; i < 3; ++i) y0[i + 1] = y0[i] + gridHeight[i] + (gridHeight[i] > 0 ? kGap : 0);
  Image out(std::max(1, x0[4] - kGap), std::max(1, y0[3] - kGap));
  if (!style.keepAlpha)
    for (int y = 0; y < out.height(); ++y)
      std::fill(&out.at(0, y), &out.at(0, y) + out.width(), glm::vec4(style.gapColour, 1.0f));
  for (size_t c = 0; c < 6; ++c) {
    const Block& b = blocks[c];
    if (b.tiles.empty()) continue;
    const auto [gx, gy] = kCell[c];
    // Centred in its grid cell.
    const int bx = x0[static_cast<size_t>(gx)] + (gridWidth[static_cast<size_t>(gx)] - b.width) / 2;
    const int by =
        y0[static_cast<size_t>(gy)] + (gridHeight[static_cast<size_t>(gy)] - b.height) / 2;
    for (size_t k = 0; k < b.tiles.size(); ++k) {
      const Image& image = *tiles[b.tiles[k]].image;
      int tx = bx, ty = by;
      for (int i = 0; i < b.column[k]; ++i) tx += b.columnWidth[static_cast<size_t>(i)];
      for (int i = 0; i < b.row[k]; ++i) ty += b.rowHeight[static_cast<size_t>(i)];
      for (int y = 0; y < image.height() && ty + y < out.height(); ++y)
        for (int x = 0; x < image.width() && tx + x < out.width(); ++x)
          out.at(tx + x, ty + y) =
              style.keepAlpha ? image.at(x, y) : glm::vec4(glm::vec3(image.at(x, y)), 1.0f);
      if (style.labels && !tiles[b.tiles[k]].label.empty()) {
        // Labels scale with the tile so they stay legible on a 4K wall and fit on a small one.
        const int scale = std::clamp(image.height() / 160, 1, 4);
        drawLabel(out, tx + scale, ty + scale, tiles[b.tiles[k]].label, scale,
                  glm::vec3(1.0f, 0.85f, 0.2f));
      }
    }
  }
  return out;
}

Image opaqueCopy(const Image& image) {
  Image out = image;
  for (int y = 0; y < out.height(); ++y)
    for (int x = 0; x < out.width(); ++x) out.at(x, y).a = 1.0f;
  return out;
}

}  // namespace sw::pipes
