- history: 3
  depth: 0
  reliability: 2
  durability: 2
  deadline:
    sec: 9223372036854775807
    nsec: 999999999
  lifespan:
    sec: 9223372036854775807
    nsec: 999999999
  liveliness: 1
  liveliness_lease_duration:
    sec: 9223372036854775807
    nsec: 999999999
  avoid_ros_namespace_conventions: false
- history: 1
  depth: 10
  reliability: 1
  durability: 1