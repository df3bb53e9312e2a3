#include "services/nodes/map_topic.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "services/config/map_file.h"

namespace sigmaplan::nodes {
namespace {

MapRejection Malformed(const std::string& what) { return {"rejected_map_malformed", what}; }

class Fnv1a {
 public:
  void Add(const void* data, std::size_t n) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h_ ^= bytes[i];
      h_ *= 0x100000001b3ull;
    }
  }
  template <class T>
  void Add(const T& value) {
    Add(&value, sizeof value);
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_{0xcbf29ce484222325ull};
};

/// A float32 resolution as the decimal it was written as (0.05f: 0.05, not
/// 0.0500000007): the shortest decimal that reads back as that float. A map
/// server reads its YAML's "resolution: 0.05" into a float32, so the walls
/// of its map are then those the file loader makes of the same file.
double DecimalOf(float value) {
  char text[32];
  const std::to_chars_result r = std::to_chars(text, text + sizeof text - 1, value);
  *r.ptr = '\0';
  return std::strtod(text, nullptr);
}

}  // namespace

std::optional<MapRejection> CheckMap(const msgs::OccupancyGrid& m, const std::string& frame_id,
                                     double max_coordinate) {
  if (m.header.frame_id != frame_id) {
    return MapRejection{"rejected_map_frame",
                        "map in frame '" + m.header.frame_id + "', expected '" + frame_id + "'"};
  }
  const std::uint64_t cells = static_cast<std::uint64_t>(m.width) * m.height;
  if (m.width < 2 || m.height < 2 || cells > msgs::kMaxMapTopicCells) {
    return Malformed("map of " + std::to_string(m.width) + " x " + std::to_string(m.height) +
                     " cells: at least 2 x 2, at most " + std::to_string(msgs::kMaxMapTopicCells) +
                     " cells");
  }
  if (!std::isfinite(m.resolution) || !(m.resolution > 0.0f)) {
    return Malformed("map resolution " + std::to_string(m.resolution) + " is not finite and > 0");
  }
  if (!std::isfinite(m.origin.x) || !std::isfinite(m.origin.y) || !std::isfinite(m.origin.yaw)) {
    return Malformed("map origin is not finite");
  }
  const double size = static_cast<double>(m.resolution) * std::max(m.width, m.height);
  if (std::max(std::abs(m.origin.x), std::abs(m.origin.y)) + size > max_coordinate) {
    return Malformed("map reaches beyond " + std::to_string(max_coordinate) + " m");
  }
  if (m.origin.yaw != 0.0) {
    return MapRejection{"rejected_map_rotated", "map origin rotated by " +
                                                    std::to_string(m.origin.yaw) +
                                                    " rad: a rotated map is not supported"};
  }
  for (std::size_t i = 0; i < m.data.size(); ++i) {
    const int v = m.data[i];
    if (v != -1 && (v < 0 || v > 100)) {
      return Malformed("map cell " + std::to_string(i) + " is " + std::to_string(v) +
                       ", not -1 (unknown) or 0..100");
    }
  }
  return std::nullopt;
}

OccupancyGrid GridOf(const msgs::OccupancyGrid& m) {
  OccupancyGrid grid;
  grid.resolution = DecimalOf(m.resolution);
  grid.origin = {m.origin.x, m.origin.y};
  grid.width = static_cast<int>(m.width);
  grid.height = static_cast<int>(m.height);
  grid.cells = m.data;
  return grid;
}

msgs::OccupancyGrid MapMessage(const OccupancyGrid& grid, const msgs::Header& header,
                               std::int64_t map_load_time_ns) {
  msgs::OccupancyGrid m;
  m.header = header;
  m.map_load_time_ns = map_load_time_ns;
  m.resolution = static_cast<float>(grid.resolution);
  m.width = static_cast<std::uint32_t>(grid.width);
  m.height = static_cast<std::uint32_t>(grid.height);
  m.origin = {grid.origin.x(), grid.origin.y(), 0.0};
  m.data = grid.cells;
  return m;
}

bool SameMap(const msgs::OccupancyGrid& a, const msgs::OccupancyGrid& b) {
  return a.width == b.width && a.height == b.height &&
         std::memcmp(&a.resolution, &b.resolution, sizeof a.resolution) == 0 &&
         a.origin.x == b.origin.x && a.origin.y == b.origin.y && a.origin.yaw == b.origin.yaw &&
         a.data == b.data;
}

std::uint64_t MapParamsHash(std::uint64_t params_hash, const msgs::OccupancyGrid& m) {
  Fnv1a h;
  h.Add(params_hash);
  h.Add(m.width);
  h.Add(m.height);
  h.Add(m.resolution);
  h.Add(m.origin.x);
  h.Add(m.origin.y);
  h.Add(m.data.data(), m.data.size());
  return h.value();
}

MapWalls BuildMapWalls(const msgs::OccupancyGrid& m, const std::vector<Wall>& walls) {
  OccupancyGrid grid = GridOf(m);
  MapWalls out;
  out.field = MapDistanceField(&grid, walls);
  out.grid = std::make_shared<const OccupancyGrid>(std::move(grid));
  return out;
}

std::string DescribeMap(const msgs::OccupancyGrid& m) {
  std::ostringstream os;
  os << m.width << " x " << m.height << " cells of " << m.resolution << " m at (" << m.origin.x
     << ", " << m.origin.y << ")";
  return os.str();
}

}  // namespace sigmaplan::nodes
