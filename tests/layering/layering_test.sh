#!/usr/bin/env bash
# The layers of docs/ARCHITECTURE.md, checked on the includes:
#  * predictor/, planner/, simulator/ include no DDS, protobuf or services header;
#  * vendor (Fast DDS, Cyclone DDS) headers and generated wire types appear
#    only in services/transport/fastdds/ and services/transport/cyclonedds/
#    (and the generated code itself), in tests/wire/, whose stand-in ROS 2
#    nodes use the vendor APIs directly on purpose, and in
#    tests/integration/raw_inject.cc, which writes raw bytes under the real
#    type names through the Fast DDS API on purpose.
# Usage: layering_test.sh SOURCE_DIR
set -uo pipefail
cd "$1" || exit 2
status=0
report() {
  echo "FAIL: $1:"
  echo "$2" | sed 's/^/  /'
  status=1
}
maths="$(grep -rnE '#include *[<"](fastdds|fastrtps|fastcdr|dds/|google/protobuf|idl/|services/|(geometry|nav|std|sigmaplan|visualization|rosgraph|builtin_interfaces|sensor)_msgs/)' \
  predictor planner simulator)"
[ -n "${maths}" ] && report "the maths folders include DDS, protobuf or services headers" "${maths}"
vendor="$(grep -rnE '#include *[<"](fastdds|fastrtps|fastcdr|dds/|(geometry|nav|std|sigmaplan|visualization|rosgraph|builtin_interfaces|sensor)_msgs/)' \
  services tests --include='*.h' --include='*.cc' |
  grep -vE '^(services/transport/(fastdds|cyclonedds)/|tests/wire/|tests/integration/raw_inject\.cc:)')"
[ -n "${vendor}" ] && report "vendor or wire types outside the transport backends" "${vendor}"
[ "${status}" -eq 0 ] && echo "layering: OK"
exit "${status}"
