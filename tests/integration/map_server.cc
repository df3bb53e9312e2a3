// A stand-in nav2_map_server: reads a map_server YAML (and its image) as
// the scenario loader does and publishes it once on `map` as the map
// server does (reliable, transient local, keep last 1), in the planning
// frame; then stays until SIGINT or SIGTERM, so that readers that come
// later get it.
//   map_server --config FILE --domain ID [--backend NAME] --map YAML
#include <chrono>
#include <thread>

#include "services/config/map_file.h"
#include "services/nodes/map_topic.h"
#include "services/nodes/node.h"

using namespace sigmaplan;
using namespace sigmaplan::nodes;

int main(int argc, char** argv) {
  NodeArgs args = ParseNodeArgs(
      argc, argv, "map-server", "Test tool: publishes a map_server YAML's map on map.",
      {{"map", "YAML", "the map_server YAML file", "", true}}, " --map map.yaml");
  return RunRole("map-server", [&] {
    const OccupancyGrid grid = LoadMapFile(args.flags.Get("map"));
    Counters qos_events;
    auto participant = MakeParticipant(args.config, "map_server", &qos_events);
    auto writer =
        participant->CreateWriter<msgs::OccupancyGrid>(transport::RosTopic(topics::kMap), kMapQos);
    const std::int64_t now = WallNs();
    const msgs::OccupancyGrid map = MapMessage(grid, {now, args.config.planner.frame_id}, now);
    writer->Write(map);
    Log("map-server", "published", DescribeMap(map));
    while (!g_stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    return 0;
  });
}
