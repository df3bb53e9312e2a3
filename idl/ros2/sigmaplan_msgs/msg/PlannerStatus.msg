# Mirrors idl/dds/sigmaplan_msgs/msg/PlannerStatus.idl field for field.
uint8 STATE_PLANNING=0      # commands come from MPPI
uint8 STATE_WAITING=1       # no goal, odometry or beliefs yet: zero command
uint8 STATE_STOPPED=2       # input stale or invalid: zero command, see reason
uint8 STATE_GOAL_REACHED=3  # within the goal tolerance: zero command until a new goal

std_msgs/Header header
uint32 iteration            # MPPI iterations so far (also while stopped or waiting)
uint8 state                 # STATE_*
string reason               # why it stopped or waits; empty when planning
int64 detection_stamp_ns    # of the beliefs planned on
int64 iteration_ns          # wall time of the iteration
uint32 samples              # M
uint32 samples_local        # evaluated by the planner
uint32 samples_remote       # evaluated by workers
uint64 missed_periods       # since start
WorkerHealth[] workers
Counter[] counters          # rejected inputs and events by reason
