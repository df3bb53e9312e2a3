// Occupancy maps in the ROS map_server format: a YAML file (image,
// resolution, origin, negate, occupied_thresh, free_thresh, mode) and the
// PGM image it names, as Nav2's map server reads them.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "predictor/distance_field.h"
#include "predictor/walls.h"

namespace sigmaplan {

/// The map of `yaml_path`, row 0 of the grid at the image's bottom (the
/// origin), each pixel's occupancy p = (255 - value) / 255 (negate: value /
/// 255): 100 above occupied_thresh, 0 below free_thresh, else -1 (mode
/// trinary) or 99 (p - free) / (occupied - free) (mode scale). Throws
/// ConfigError naming the file, line and key, or the image and what is wrong.
OccupancyGrid LoadMapFile(const std::string& yaml_path);

/// The planner's walls of a map (a map file's, or one from the `map` topic):
/// `walls` (the scenario's) drawn into *grid, then its distance field at
/// DistanceField's thresholds (>= 50 occupied, unknown occupied). Throws
/// std::invalid_argument for a grid DistanceField refuses.
std::shared_ptr<const DistanceField> MapDistanceField(OccupancyGrid* grid,
                                                      const std::vector<Wall>& walls);

}  // namespace sigmaplan
