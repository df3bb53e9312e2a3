# Mirrors idl/dds/sigmaplan_msgs/msg/RolloutRequest.idl field for field.
std_msgs/Header header
uint32 iteration        # MPPI iteration (part of the RNG key)
uint64 seed             # RNG seed: workers regenerate the samples from (seed, iteration, sample)
uint64 params_hash      # hash of the model and planner parameters; workers refuse a mismatch
int64 deadline_ns       # system clock: costs arriving later are not used
uint32 samples          # M of the iteration
float64[3] robot_state  # [m, m, rad]
float64[2] goal         # [m]
float64[] nominal       # 2 x H nominal controls v, column-major (u_x0, u_y0, u_x1, ...)
AgentBelief[] agents    # the snapshot planned against
RolloutShard[] shards
float64[] path          # 2 x n local path to follow, column-major (x0, y0, x1, ...); empty: none
float64 obstruction_scale  # cost.obstruction_weight times this in the iteration: 1, or in a standoff cost.standoff.obstruction_gain
