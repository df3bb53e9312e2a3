rosbag2_bagfile_information:
  version: 4
  storage_identifier: 'sqlite3'
  relative_file_paths:
  - split_0.db3
  - split_1.db3  # a comment
  duration:
    nanoseconds: 40
  starting_time:
    nanoseconds_since_epoch: 10
  message_count: 5
  topics_with_message_count:
    - message_count: 5
      topic_metadata:
        name: "/cmd_vel"
        type: geometry_msgs/msg/Twist
        serialization_format: cdr
        offered_qos_profiles: ''
  compression_format: ""
  compression_mode: ""
