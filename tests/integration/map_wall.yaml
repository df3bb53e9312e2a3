# The map of map_test.sh (ROS map_server format): 9 m x 6 m at 5 cm, free
# but for a wall 20 cm thick across x = 3 m from y = -1.5 to 1.5 m, between
# the robot's start (0, 0) and its goal (6, 0). scenario_map.pbtxt does not
# have it; the stand-in map server (map_server.cc) and the simulator do.
image: map_wall.pgm
resolution: 0.05
origin: [-1.5, -3.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
