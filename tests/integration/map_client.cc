// A reader that joins late: subscribes to `map` (transient local, as RViz or
// a planner started later) once the simulator has published its map, and
// requires that it gets the simulator's world map: in the simulator's
// frame, the cells of the scenario's grid. Exit 0 on success, 1 with the
// reason.
//   map_client --config SIMULATOR_FILE --domain ID [--backend NAME]
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <optional>

#include "services/nodes/map_topic.h"
#include "services/nodes/node.h"

using namespace sigmaplan;
using namespace sigmaplan::nodes;

int main(int argc, char** argv) {
  NodeArgs args = ParseNodeArgs(argc, argv, "map-client",
                                "Test tool: a late reader of map gets the simulator's map.");
  const PipelineConfig& config = args.config;
  if (!config.scenario.grid) {
    std::cout << "FAIL: the scenario of " << config.source << " has no map" << std::endl;
    return 1;
  }
  Counters qos_events;
  auto participant = MakeParticipant(config, "map_client", &qos_events);
  std::mutex mutex;
  std::condition_variable cv;
  std::optional<msgs::OccupancyGrid> got;
  int samples = 0;
  auto reader = participant->CreateReader<msgs::OccupancyGrid>(
      transport::RosTopic(topics::kMap), kMapQos, [&](const msgs::OccupancyGrid& m) {
        std::lock_guard<std::mutex> lock(mutex);
        got = m;
        ++samples;
        cv.notify_all();
      });
  std::unique_lock<std::mutex> lock(mutex);
  if (!cv.wait_for(lock, std::chrono::seconds(20), [&] { return got.has_value(); })) {
    std::cout << "FAIL: no map on map within 20 s (a late reader of a transient-local writer)"
              << std::endl;
    return 1;
  }
  std::cout << "late reader got " << samples << " map(s): " << DescribeMap(*got) << " in frame '"
            << got->header.frame_id << "'" << std::endl;
  if (got->header.frame_id != config.simulator.frame_id) {
    std::cout << "FAIL: the map is in frame '" << got->header.frame_id << "', not the simulator's '"
              << config.simulator.frame_id << "'" << std::endl;
    return 1;
  }
  if (!SameMap(*got, MapMessage(*config.scenario.grid, {}, 0))) {
    std::cout << "FAIL: the map is not the simulator's world map" << std::endl;
    return 1;
  }
  std::cout << "PASS: a late reader got the simulator's map" << std::endl;
  return 0;
}
