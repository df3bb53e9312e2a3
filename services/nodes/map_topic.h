// The occupancy map on `map` (nav_msgs/OccupancyGrid, as nav2_map_server
// publishes it): the simulator publishes its world's map; the planner and
// its workers take a map from it in place of the scenario's. Pure
// functions, shared so that the planner and the workers make the same
// walls and the same parameter hash of one map.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "predictor/distance_field.h"
#include "predictor/walls.h"
#include "services/transport/messages.h"

namespace sigmaplan::nodes {

/// Why a map from `map` is refused: the counter it is counted under and
/// what is wrong with it.
struct MapRejection {
  std::string counter;
  std::string what;
};

/// Whether `m` can be the planner's map in `frame_id`; else the rejection:
/// rejected_map_frame (another frame), rejected_map_rotated (an origin with
/// a yaw: not supported, as with map files) or rejected_map_malformed (fewer
/// than 2 x 2 or more than msgs::kMaxMapTopicCells cells, a resolution not
/// finite and > 0, an origin not finite, a map reaching beyond
/// `max_coordinate` [m], a cell not in {-1} and [0, 100]). The converters
/// have checked that data holds width x height cells.
std::optional<MapRejection> CheckMap(const msgs::OccupancyGrid& m, const std::string& frame_id,
                                     double max_coordinate);

/// The grid of a (checked) map message: the float32 resolution as the
/// shortest decimal that reads back as it (0.05f: 0.05, as a map file's
/// YAML has it), the origin as sent.
OccupancyGrid GridOf(const msgs::OccupancyGrid& m);

/// The message of `grid` (resolution as float32, as on the wire).
msgs::OccupancyGrid MapMessage(const OccupancyGrid& grid, const msgs::Header& header,
                               std::int64_t map_load_time_ns);

/// Whether two maps have the same cells where they are: width, height,
/// resolution, origin and data (header and load time aside).
bool SameMap(const msgs::OccupancyGrid& a, const msgs::OccupancyGrid& b);

/// The parameter hash of a planner or worker that uses the map `m` from
/// `map` with the parameters of `params_hash` (PipelineConfig::params_hash):
/// FNV-1a of both. A worker with another map, or none, has another hash
/// and is not used (ShardCoordinator), so the costs stay bit-identical.
std::uint64_t MapParamsHash(std::uint64_t params_hash, const msgs::OccupancyGrid& m);

/// A map from `map` made into the planner's walls: its grid with `walls`
/// (the scenario's) drawn in and the distance field of that grid, exactly
/// as the scenario loader makes them of a map file (MapDistanceField).
struct MapWalls {
  std::shared_ptr<const OccupancyGrid> grid;
  std::shared_ptr<const DistanceField> field;
};
MapWalls BuildMapWalls(const msgs::OccupancyGrid& m, const std::vector<Wall>& walls);

/// "506 x 1097 cells of 0.05 m at (-12.7, -27.4)": a map in a log line.
std::string DescribeMap(const msgs::OccupancyGrid& m);

}  // namespace sigmaplan::nodes
