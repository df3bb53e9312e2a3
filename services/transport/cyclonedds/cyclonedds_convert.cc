#include "services/transport/cyclonedds/cyclonedds_convert.h"

#include <algorithm>
#include <iterator>
#include <type_traits>

#include "services/transport/wire_common.h"

namespace sigmaplan::transport::cyclonedds {
namespace {

/// The C types hold `char*`; Cyclone never writes through a sample it sends.
char* EmptyString() {
  static char empty[] = "";
  return empty;
}

std::string FromCString(const char* s) { return s == nullptr ? std::string() : std::string(s); }

template <class WireTime>
void TimeToWire(std::int64_t ns, WireTime* t) {
  const wire::SecNanosec split = wire::SplitNs(ns);
  t->sec = split.sec;
  t->nanosec = split.nanosec;
}

template <class WireTime>
std::int64_t TimeFromWire(const WireTime& t) {
  return wire::JoinNs(t.sec, t.nanosec);
}

void HeaderToWire(const msgs::Header& in, std_msgs_msg_dds__Header_* out, Arena* arena) {
  TimeToWire(in.stamp_ns, &out->stamp);
  out->frame_id = arena->String(in.frame_id);
}

void HeaderFromWire(const std_msgs_msg_dds__Header_& in, msgs::Header* out) {
  out->stamp_ns = TimeFromWire(in.stamp);
  out->frame_id = FromCString(in.frame_id);
}

/// geometry_msgs Vector3 and Point (same fields).
template <class WireVector>
void VectorToWire(const Eigen::Vector3d& v, WireVector* out) {
  out->x = v.x();
  out->y = v.y();
  out->z = v.z();
}

template <class WireVector>
Eigen::Vector3d VectorFromWire(const WireVector& v) {
  return {v.x, v.y, v.z};
}

void PoseToWire(const msgs::Pose2& in, geometry_msgs_msg_dds__Pose_* out) {
  out->position = {in.x, in.y, 0.0};
  out->orientation = {0.0, 0.0, wire::QuaternionZ(in.yaw), wire::QuaternionW(in.yaw)};
}

msgs::Pose2 PoseFromWire(const geometry_msgs_msg_dds__Pose_& in) {
  const auto& q = in.orientation;
  return {in.position.x, in.position.y, wire::YawOf(q.x, q.y, q.z, q.w)};
}

void TwistToWire(const msgs::Twist& in, geometry_msgs_msg_dds__Twist_* out) {
  VectorToWire(in.linear, &out->linear);
  VectorToWire(in.angular, &out->angular);
}

msgs::Twist TwistFromWire(const geometry_msgs_msg_dds__Twist_& in) {
  return {VectorFromWire(in.linear), VectorFromWire(in.angular)};
}

void Matrix2ToArray(const Eigen::Matrix2d& m, double* a) {
  a[0] = m(0, 0);
  a[1] = m(0, 1);
  a[2] = m(1, 0);
  a[3] = m(1, 1);
}

Eigen::Matrix2d Matrix2FromArray(const double* a) {
  Eigen::Matrix2d m;
  m << a[0], a[1], a[2], a[3];
  return m;
}

template <int N>
void VectorToArray(const Eigen::Matrix<double, N, 1>& v, double* a) {
  for (int i = 0; i < N; ++i) a[i] = v[i];
}

template <int N>
Eigen::Matrix<double, N, 1> VectorFromArray(const double* a) {
  return Eigen::Map<const Eigen::Matrix<double, N, 1>>(a);
}

/// Sizes a C sequence to n arena-owned, zeroed elements; returns its buffer.
template <class Seq>
auto Resize(Seq* seq, std::size_t n, Arena* arena) -> decltype(seq->_buffer) {
  using Element = std::remove_pointer_t<decltype(seq->_buffer)>;
  seq->_buffer = arena->Array<Element>(n);
  seq->_length = seq->_maximum = static_cast<std::uint32_t>(n);
  seq->_release = false;
  return seq->_buffer;
}

void DoublesToWire(const double* values, std::size_t n, dds_sequence_double* out, Arena* arena) {
  double* buffer = Resize(out, n, arena);
  for (std::size_t i = 0; i < n; ++i) buffer[i] = values[i];
}

std::vector<double> DoublesFromWire(const dds_sequence_double& in) {
  return in._length == 0 ? std::vector<double>()
                         : std::vector<double>(in._buffer, in._buffer + in._length);
}

/// rows x cols matrix <-> column-major sequence.
template <int Rows>
void MatrixToWire(const Eigen::Matrix<double, Rows, Eigen::Dynamic>& m, dds_sequence_double* out,
                  Arena* arena) {
  DoublesToWire(m.data(), static_cast<std::size_t>(m.size()), out, arena);
}

template <int Rows>
bool MatrixFromWire(const dds_sequence_double& in, const char* field,
                    Eigen::Matrix<double, Rows, Eigen::Dynamic>* m, std::string* error) {
  if (!wire::CheckRows(in._length, Rows, field, error)) return false;
  m->resize(Rows, static_cast<Eigen::Index>(in._length / Rows));
  for (std::uint32_t i = 0; i < in._length; ++i) m->data()[i] = in._buffer[i];
  return true;
}

void CountersToWire(const std::vector<msgs::Counter>& in,
                    dds_sequence_sigmaplan_msgs_msg_dds__Counter_* out, Arena* arena) {
  auto* w = Resize(out, in.size(), arena);
  for (std::size_t i = 0; i < in.size(); ++i) {
    w[i].name = arena->String(in[i].name);
    w[i].count = in[i].count;
  }
}

std::vector<msgs::Counter> CountersFromWire(
    const dds_sequence_sigmaplan_msgs_msg_dds__Counter_& in) {
  std::vector<msgs::Counter> out(in._length);
  for (std::uint32_t i = 0; i < in._length; ++i) {
    out[i] = {FromCString(in._buffer[i].name), in._buffer[i].count};
  }
  return out;
}

void BeliefsToWire(const std::vector<msgs::AgentBeliefMsg>& in,
                   dds_sequence_sigmaplan_msgs_msg_dds__AgentBelief_* out, Arena* arena) {
  auto* w = Resize(out, in.size(), arena);
  for (std::size_t i = 0; i < in.size(); ++i) {
    w[i].id = in[i].id;
    VectorToArray(in[i].position, w[i].position);
    Matrix2ToArray(in[i].covariance, w[i].position_covariance);
    VectorToArray(in[i].velocity, w[i].velocity);
    w[i].last_seen_ns = in[i].last_seen_ns;
  }
}

std::vector<msgs::AgentBeliefMsg> BeliefsFromWire(
    const dds_sequence_sigmaplan_msgs_msg_dds__AgentBelief_& in) {
  std::vector<msgs::AgentBeliefMsg> out(in._length);
  for (std::uint32_t i = 0; i < in._length; ++i) {
    const auto& w = in._buffer[i];
    out[i].id = w.id;
    out[i].position = VectorFromArray<2>(w.position);
    out[i].covariance = Matrix2FromArray(w.position_covariance);
    out[i].velocity = VectorFromArray<2>(w.velocity);
    out[i].last_seen_ns = w.last_seen_ns;
  }
  return out;
}

void PoseStampedToWire(const msgs::PoseStamped& in, geometry_msgs_msg_dds__PoseStamped_* out,
                       Arena* arena) {
  HeaderToWire(in.header, &out->header, arena);
  PoseToWire(in.pose, &out->pose);
}

void PoseStampedFromWire(const geometry_msgs_msg_dds__PoseStamped_& in, msgs::PoseStamped* out) {
  HeaderFromWire(in.header, &out->header);
  out->pose = PoseFromWire(in.pose);
}

}  // namespace

// ---- ROS 2 standard types ----

void ToWire(const msgs::Twist& in, Wire<msgs::Twist>::Type* out, Arena*) { TwistToWire(in, out); }
bool FromWire(const Wire<msgs::Twist>::Type& in, msgs::Twist* out, std::string*) {
  *out = TwistFromWire(in);
  return true;
}

void ToWire(const msgs::PoseStamped& in, Wire<msgs::PoseStamped>::Type* out, Arena* arena) {
  PoseStampedToWire(in, out, arena);
}
bool FromWire(const Wire<msgs::PoseStamped>::Type& in, msgs::PoseStamped* out, std::string*) {
  PoseStampedFromWire(in, out);
  return true;
}

void ToWire(const msgs::Odometry& in, Wire<msgs::Odometry>::Type* out, Arena* arena) {
  HeaderToWire(in.header, &out->header, arena);
  out->child_frame_id = arena->String(in.child_frame_id);
  PoseToWire(in.pose, &out->pose.pose);  // covariances stay zero
  TwistToWire(in.twist, &out->twist.twist);
}
bool FromWire(const Wire<msgs::Odometry>::Type& in, msgs::Odometry* out, std::string*) {
  HeaderFromWire(in.header, &out->header);
  out->child_frame_id = FromCString(in.child_frame_id);
  out->pose = PoseFromWire(in.pose.pose);
  out->twist = TwistFromWire(in.twist.twist);
  return true;
}

void ToWire(const msgs::Path& in, Wire<msgs::Path>::Type* out, Arena* arena) {
  HeaderToWire(in.header, &out->header, arena);
  auto* poses = Resize(&out->poses, in.poses.size(), arena);
  for (std::size_t i = 0; i < in.poses.size(); ++i)
    PoseStampedToWire(in.poses[i], &poses[i], arena);
}
bool FromWire(const Wire<msgs::Path>::Type& in, msgs::Path* out, std::string* error) {
  if (!wire::CheckPathPoses(in.poses._length, msgs::kMaxPathPoses, error)) return false;
  HeaderFromWire(in.header, &out->header);
  out->poses.resize(in.poses._length);
  for (std::uint32_t i = 0; i < in.poses._length; ++i) {
    PoseStampedFromWire(in.poses._buffer[i], &out->poses[i]);
  }
  return true;
}

void ToWire(const msgs::OccupancyGrid& in, Wire<msgs::OccupancyGrid>::Type* out, Arena* arena) {
  HeaderToWire(in.header, &out->header, arena);
  TimeToWire(in.map_load_time_ns, &out->info.map_load_time);
  out->info.resolution = in.resolution;
  out->info.width = in.width;
  out->info.height = in.height;
  PoseToWire(in.origin, &out->info.origin);
  std::int8_t* cells = Resize(&out->data, in.data.size(), arena);
  std::copy(in.data.begin(), in.data.end(), cells);
}
bool FromWire(const Wire<msgs::OccupancyGrid>::Type& in, msgs::OccupancyGrid* out,
              std::string* error) {
  if (!wire::CheckGridShape(in.info.width, in.info.height, in.data._length, error)) return false;
  HeaderFromWire(in.header, &out->header);
  out->map_load_time_ns = TimeFromWire(in.info.map_load_time);
  out->resolution = in.info.resolution;
  out->width = in.info.width;
  out->height = in.info.height;
  out->origin = PoseFromWire(in.info.origin);
  out->data.assign(in.data._buffer, in.data._buffer + in.data._length);
  return true;
}

void ToWire(const msgs::Clock& in, Wire<msgs::Clock>::Type* out, Arena*) {
  TimeToWire(in.clock_ns, &out->clock);
}
bool FromWire(const Wire<msgs::Clock>::Type& in, msgs::Clock* out, std::string*) {
  out->clock_ns = TimeFromWire(in.clock);
  return true;
}

void ToWire(const msgs::MarkerArray& in, Wire<msgs::MarkerArray>::Type* out, Arena* arena) {
  auto* markers = Resize(&out->markers, in.markers.size(), arena);
  for (std::size_t i = 0; i < in.markers.size(); ++i) {
    const msgs::Marker& m = in.markers[i];
    visualization_msgs_msg_dds__Marker_& w = markers[i];
    HeaderToWire(m.header, &w.header, arena);
    w.ns = arena->String(m.ns);
    w.id = m.id;
    w.type = m.type;
    w.action = m.action;
    PoseToWire(msgs::Pose2{m.position.x(), m.position.y(), m.yaw}, &w.pose);
    w.pose.position.z = m.position.z();
    VectorToWire(m.scale, &w.scale);
    w.color = {m.color[0], m.color[1], m.color[2], m.color[3]};
    TimeToWire(m.lifetime_ns, &w.lifetime);
    w.frame_locked = false;
    auto* points = Resize(&w.points, m.points.size(), arena);
    for (std::size_t p = 0; p < m.points.size(); ++p) VectorToWire(m.points[p], &points[p]);
    // Unused strings are sent empty, never null.
    w.texture_resource = EmptyString();
    w.texture.header.frame_id = EmptyString();
    w.texture.format = EmptyString();
    w.text = EmptyString();
    w.mesh_resource = EmptyString();
    w.mesh_file.filename = EmptyString();
  }
}
bool FromWire(const Wire<msgs::MarkerArray>::Type& in, msgs::MarkerArray* out, std::string*) {
  out->markers.resize(in.markers._length);
  for (std::uint32_t i = 0; i < in.markers._length; ++i) {
    const visualization_msgs_msg_dds__Marker_& w = in.markers._buffer[i];
    msgs::Marker& m = out->markers[i];
    HeaderFromWire(w.header, &m.header);
    m.ns = FromCString(w.ns);
    m.id = w.id;
    m.type = w.type;
    m.action = w.action;
    const msgs::Pose2 pose = PoseFromWire(w.pose);
    m.position = {pose.x, pose.y, w.pose.position.z};
    m.yaw = pose.yaw;
    m.scale = VectorFromWire(w.scale);
    m.color = {w.color.r, w.color.g, w.color.b, w.color.a};
    m.lifetime_ns = TimeFromWire(w.lifetime);
    m.points.resize(w.points._length);
    for (std::uint32_t p = 0; p < w.points._length; ++p) {
      m.points[p] = VectorFromWire(w.points._buffer[p]);
    }
  }
  return true;
}

// ---- sigmaplan_msgs ----

void ToWire(const msgs::AgentDetections& in, Wire<msgs::AgentDetections>::Type* out, Arena* arena) {
  HeaderToWire(in.header, &out->header, arena);
  auto* w = Resize(&out->detections, in.detections.size(), arena);
  for (std::size_t i = 0; i < in.detections.size(); ++i) {
    const msgs::AgentDetection& d = in.detections[i];
    w[i].id = d.id;
    w[i].position = {d.position.x(), d.position.y(), 0.0};
    w[i].has_covariance = d.has_covariance;
    Matrix2ToArray(d.covariance, w[i].covariance);
  }
}
bool FromWire(const Wire<msgs::AgentDetections>::Type& in, msgs::AgentDetections* out,
              std::string*) {
  HeaderFromWire(in.header, &out->header);
  out->detections.resize(in.detections._length);
  for (std::uint32_t i = 0; i < in.detections._length; ++i) {
    const auto& w = in.detections._buffer[i];
    msgs::AgentDetection& d = out->detections[i];
    d.id = w.id;
    d.position = {w.position.x, w.position.y};
    d.has_covariance = w.has_covariance;
    d.covariance = Matrix2FromArray(w.covariance);
  }
  return true;
}

void ToWire(const msgs::AgentBeliefs& in, Wire<msgs::AgentBeliefs>::Type* out, Arena* arena) {
  HeaderToWire(in.header, &out->header, arena);
  out->detection_stamp_ns = in.detection_stamp_ns;
  BeliefsToWire(in.agents, &out->agents, arena);
}
bool FromWire(const Wire<msgs::AgentBeliefs>::Type& in, msgs::AgentBeliefs* out, std::string*) {
  HeaderFromWire(in.header, &out->header);
  out->detection_stamp_ns = in.detection_stamp_ns;
  out->agents = BeliefsFromWire(in.agents);
  return true;
}

void ToWire(const msgs::RolloutRequest& in, Wire<msgs::RolloutRequest>::Type* out, Arena* arena) {
  HeaderToWire(in.header, &out->header, arena);
  out->iteration = in.iteration;
  out->seed = in.seed;
  out->params_hash = in.params_hash;
  out->deadline_ns = in.deadline_ns;
  out->samples = in.samples;
  VectorToArray(in.robot_state, out->robot_state);
  VectorToArray(in.goal, out->goal);
  MatrixToWire<2>(in.nominal, &out->nominal, arena);
  BeliefsToWire(in.agents, &out->agents, arena);
  auto* shards = Resize(&out->shards, in.shards.size(), arena);
  for (std::size_t i = 0; i < in.shards.size(); ++i) {
    shards[i].worker_id = arena->String(in.shards[i].worker_id);
    shards[i].begin = in.shards[i].begin;
    shards[i].end = in.shards[i].end;
  }
  MatrixToWire<2>(in.path, &out->path, arena);
  out->obstruction_scale = in.obstruction_scale;
}
bool FromWire(const Wire<msgs::RolloutRequest>::Type& in, msgs::RolloutRequest* out,
              std::string* error) {
  HeaderFromWire(in.header, &out->header);
  out->iteration = in.iteration;
  out->seed = in.seed;
  out->params_hash = in.params_hash;
  out->deadline_ns = in.deadline_ns;
  out->samples = in.samples;
  out->robot_state = VectorFromArray<3>(in.robot_state);
  out->goal = VectorFromArray<2>(in.goal);
  if (!MatrixFromWire<2>(in.nominal, "nominal", &out->nominal, error)) return false;
  out->agents = BeliefsFromWire(in.agents);
  out->shards.resize(in.shards._length);
  for (std::uint32_t i = 0; i < in.shards._length; ++i) {
    const auto& s = in.shards._buffer[i];
    out->shards[i] = {FromCString(s.worker_id), s.begin, s.end};
    if (!wire::CheckWorkerId(out->shards[i].worker_id, msgs::kMaxWorkerIdLength,
                             "a shard's worker_id", error)) {
      return false;
    }
  }
  out->obstruction_scale = in.obstruction_scale;
  return MatrixFromWire<2>(in.path, "path", &out->path, error);
}

void ToWire(const msgs::RolloutCosts& in, Wire<msgs::RolloutCosts>::Type* out, Arena* arena) {
  HeaderToWire(in.header, &out->header, arena);
  out->iteration = in.iteration;
  out->worker_id = arena->String(in.worker_id);
  out->params_hash = in.params_hash;
  out->begin = in.begin;
  out->end = in.end;
  DoublesToWire(in.costs.data(), in.costs.size(), &out->costs, arena);
  out->jittered = in.jittered;
  out->non_finite = in.non_finite;
  out->compute_ns = in.compute_ns;
}
bool FromWire(const Wire<msgs::RolloutCosts>::Type& in, msgs::RolloutCosts* out,
              std::string* error) {
  HeaderFromWire(in.header, &out->header);
  out->iteration = in.iteration;
  out->worker_id = FromCString(in.worker_id);
  if (!wire::CheckWorkerId(out->worker_id, msgs::kMaxWorkerIdLength, "worker_id", error)) {
    return false;
  }
  out->params_hash = in.params_hash;
  out->begin = in.begin;
  out->end = in.end;
  out->costs = DoublesFromWire(in.costs);
  out->jittered = in.jittered;
  out->non_finite = in.non_finite;
  out->compute_ns = in.compute_ns;
  return true;
}

void ToWire(const msgs::AgentForecast& in, Wire<msgs::AgentForecast>::Type* out, Arena* arena) {
  HeaderToWire(in.header, &out->header, arena);
  out->iteration = in.iteration;
  out->dt = in.dt;
  auto* agents = Resize(&out->agents, in.agents.size(), arena);
  for (std::size_t a = 0; a < in.agents.size(); ++a) {
    agents[a].id = in.agents[a].id;
    auto* steps = Resize(&agents[a].steps, in.agents[a].steps.size(), arena);
    for (std::size_t k = 0; k < in.agents[a].steps.size(); ++k) {
      const msgs::ForecastStep& s = in.agents[a].steps[k];
      VectorToArray(s.mean, steps[k].mean);
      Matrix2ToArray(s.covariance, steps[k].covariance);
      double* points = Resize(&steps[k].sigma_points, 2 * s.sigma_points.size(), arena);
      for (std::size_t i = 0; i < s.sigma_points.size(); ++i) {
        points[2 * i] = s.sigma_points[i].x();
        points[2 * i + 1] = s.sigma_points[i].y();
      }
      steps[k].min_lcb = s.min_lcb;
    }
  }
}
bool FromWire(const Wire<msgs::AgentForecast>::Type& in, msgs::AgentForecast* out,
              std::string* error) {
  HeaderFromWire(in.header, &out->header);
  out->iteration = in.iteration;
  out->dt = in.dt;
  out->agents.resize(in.agents._length);
  for (std::uint32_t a = 0; a < in.agents._length; ++a) {
    const auto& wa = in.agents._buffer[a];
    out->agents[a].id = wa.id;
    out->agents[a].steps.resize(wa.steps._length);
    for (std::uint32_t k = 0; k < wa.steps._length; ++k) {
      const auto& ws = wa.steps._buffer[k];
      msgs::ForecastStep& s = out->agents[a].steps[k];
      s.mean = VectorFromArray<2>(ws.mean);
      s.covariance = Matrix2FromArray(ws.covariance);
      Eigen::Matrix2Xd points;
      if (!MatrixFromWire<2>(ws.sigma_points, "sigma_points", &points, error)) return false;
      s.sigma_points.resize(static_cast<std::size_t>(points.cols()));
      for (Eigen::Index i = 0; i < points.cols(); ++i) {
        s.sigma_points[static_cast<std::size_t>(i)] = points.col(i);
      }
      s.min_lcb = ws.min_lcb;
    }
  }
  return true;
}

void ToWire(const msgs::PlanMsg& in, Wire<msgs::PlanMsg>::Type* out, Arena* arena) {
  HeaderToWire(in.header, &out->header, arena);
  out->iteration = in.iteration;
  out->detection_stamp_ns = in.detection_stamp_ns;
  out->dt = in.dt;
  VectorToArray(in.robot_state, out->robot_state);
  MatrixToWire<2>(in.controls, &out->controls, arena);
  MatrixToWire<3>(in.states, &out->states, arena);
  out->min_cost = in.min_cost;
  out->effective_samples = in.effective_samples;
}
bool FromWire(const Wire<msgs::PlanMsg>::Type& in, msgs::PlanMsg* out, std::string* error) {
  HeaderFromWire(in.header, &out->header);
  out->iteration = in.iteration;
  out->detection_stamp_ns = in.detection_stamp_ns;
  out->dt = in.dt;
  out->robot_state = VectorFromArray<3>(in.robot_state);
  out->min_cost = in.min_cost;
  out->effective_samples = in.effective_samples;
  return MatrixFromWire<2>(in.controls, "controls", &out->controls, error) &&
         MatrixFromWire<3>(in.states, "states", &out->states, error) &&
         wire::CheckPlanShape(out->controls.cols(), out->states.cols(), error);
}

void ToWire(const msgs::PlannerStatus& in, Wire<msgs::PlannerStatus>::Type* out, Arena* arena) {
  HeaderToWire(in.header, &out->header, arena);
  out->iteration = in.iteration;
  out->state = in.state;
  out->reason = arena->String(in.reason);
  out->detection_stamp_ns = in.detection_stamp_ns;
  out->iteration_ns = in.iteration_ns;
  out->samples = in.samples;
  out->samples_local = in.samples_local;
  out->samples_remote = in.samples_remote;
  out->missed_periods = in.missed_periods;
  auto* workers = Resize(&out->workers, in.workers.size(), arena);
  for (std::size_t i = 0; i < in.workers.size(); ++i) {
    const msgs::WorkerHealth& h = in.workers[i];
    workers[i].worker_id = arena->String(h.worker_id);
    workers[i].alive = h.alive;
    workers[i].shards_assigned = h.shards_assigned;
    workers[i].shards_returned = h.shards_returned;
    workers[i].shards_late = h.shards_late;
  }
  CountersToWire(in.counters, &out->counters, arena);
}
bool FromWire(const Wire<msgs::PlannerStatus>::Type& in, msgs::PlannerStatus* out,
              std::string* error) {
  HeaderFromWire(in.header, &out->header);
  out->iteration = in.iteration;
  out->state = in.state;
  out->reason = FromCString(in.reason);
  out->detection_stamp_ns = in.detection_stamp_ns;
  out->iteration_ns = in.iteration_ns;
  out->samples = in.samples;
  out->samples_local = in.samples_local;
  out->samples_remote = in.samples_remote;
  out->missed_periods = in.missed_periods;
  out->workers.resize(in.workers._length);
  for (std::uint32_t i = 0; i < in.workers._length; ++i) {
    const auto& w = in.workers._buffer[i];
    out->workers[i] = {FromCString(w.worker_id), w.alive, w.shards_assigned, w.shards_returned,
                       w.shards_late};
    if (!wire::CheckWorkerId(out->workers[i].worker_id, msgs::kMaxWorkerIdLength,
                             "a worker's worker_id", error)) {
      return false;
    }
  }
  out->counters = CountersFromWire(in.counters);
  return true;
}

void ToWire(const msgs::WorkerStatus& in, Wire<msgs::WorkerStatus>::Type* out, Arena* arena) {
  HeaderToWire(in.header, &out->header, arena);
  out->worker_id = arena->String(in.worker_id);
  out->params_hash = in.params_hash;
  out->threads = in.threads;
  out->shards_evaluated = in.shards_evaluated;
  out->samples_evaluated = in.samples_evaluated;
  CountersToWire(in.counters, &out->counters, arena);
}
bool FromWire(const Wire<msgs::WorkerStatus>::Type& in, msgs::WorkerStatus* out,
              std::string* error) {
  HeaderFromWire(in.header, &out->header);
  out->worker_id = FromCString(in.worker_id);
  if (!wire::CheckWorkerId(out->worker_id, msgs::kMaxWorkerIdLength, "worker_id", error)) {
    return false;
  }
  out->params_hash = in.params_hash;
  out->threads = in.threads;
  out->shards_evaluated = in.shards_evaluated;
  out->samples_evaluated = in.samples_evaluated;
  out->counters = CountersFromWire(in.counters);
  return true;
}

void ToWire(const msgs::EstimatorStatus& in, Wire<msgs::EstimatorStatus>::Type* out, Arena* arena) {
  HeaderToWire(in.header, &out->header, arena);
  out->tracks = in.tracks;
  out->detections_accepted = in.detections_accepted;
  CountersToWire(in.counters, &out->counters, arena);
}
bool FromWire(const Wire<msgs::EstimatorStatus>::Type& in, msgs::EstimatorStatus* out,
              std::string*) {
  HeaderFromWire(in.header, &out->header);
  out->tracks = in.tracks;
  out->detections_accepted = in.detections_accepted;
  out->counters = CountersFromWire(in.counters);
  return true;
}

void ToWire(const msgs::AgentStates& in, Wire<msgs::AgentStates>::Type* out, Arena* arena) {
  HeaderToWire(in.header, &out->header, arena);
  auto* agents = Resize(&out->agents, in.agents.size(), arena);
  for (std::size_t i = 0; i < in.agents.size(); ++i) {
    agents[i].id = in.agents[i].id;
    VectorToArray(in.agents[i].position, agents[i].position);
    VectorToArray(in.agents[i].velocity, agents[i].velocity);
  }
}
bool FromWire(const Wire<msgs::AgentStates>::Type& in, msgs::AgentStates* out, std::string*) {
  HeaderFromWire(in.header, &out->header);
  out->agents.resize(in.agents._length);
  for (std::uint32_t i = 0; i < in.agents._length; ++i) {
    const auto& a = in.agents._buffer[i];
    out->agents[i] = {a.id, VectorFromArray<2>(a.position), VectorFromArray<2>(a.velocity)};
  }
  return true;
}

// ---- tf2_msgs ----

void ToWire(const msgs::TfMessage& in, Wire<msgs::TfMessage>::Type* out, Arena* arena) {
  auto* transforms = Resize(&out->transforms, in.transforms.size(), arena);
  for (std::size_t i = 0; i < in.transforms.size(); ++i) {
    const msgs::TransformStamped& t = in.transforms[i];
    HeaderToWire(t.header, &transforms[i].header, arena);
    transforms[i].child_frame_id = arena->String(t.child_frame_id);
    transforms[i].transform.translation = {t.transform.x, t.transform.y, 0.0};
    transforms[i].transform.rotation = {0.0, 0.0, wire::QuaternionZ(t.transform.yaw),
                                        wire::QuaternionW(t.transform.yaw)};
  }
}
bool FromWire(const Wire<msgs::TfMessage>::Type& in, msgs::TfMessage* out, std::string*) {
  out->transforms.resize(in.transforms._length);
  for (std::uint32_t i = 0; i < in.transforms._length; ++i) {
    const auto& w = in.transforms._buffer[i];
    msgs::TransformStamped& t = out->transforms[i];
    HeaderFromWire(w.header, &t.header);
    t.child_frame_id = FromCString(w.child_frame_id);
    const auto& q = w.transform.rotation;
    t.transform = {w.transform.translation.x, w.transform.translation.y,
                   wire::YawOf(q.x, q.y, q.z, q.w)};
  }
  return true;
}

// ---- rmw_dds_common ----

namespace {
/// A string<N> field (an inline char[N + 1]): `s` cut to N characters.
template <std::size_t Size>
void BoundedToWire(const std::string& s, char (&out)[Size]) {
  const std::size_t n = std::min(s.size(), Size - 1);
  std::copy(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(n), out);
  out[n] = '\0';
}
}  // namespace

void ToWire(const msgs::ParticipantEntitiesInfo& in, Wire<msgs::ParticipantEntitiesInfo>::Type* out,
            Arena* arena) {
  auto gids = [arena](const std::vector<msgs::Gid>& from,
                      dds_sequence_rmw_dds_common_msg_dds__Gid_* to) {
    auto* w = Resize(to, from.size(), arena);
    for (std::size_t i = 0; i < from.size(); ++i) {
      std::copy(from[i].begin(), from[i].end(), w[i].data);
    }
  };
  std::copy(in.gid.begin(), in.gid.end(), out->gid.data);
  auto* nodes = Resize(&out->node_entities_info_seq, in.nodes.size(), arena);
  for (std::size_t i = 0; i < in.nodes.size(); ++i) {
    BoundedToWire(in.nodes[i].node_namespace, nodes[i].node_namespace);
    BoundedToWire(in.nodes[i].node_name, nodes[i].node_name);
    gids(in.nodes[i].reader_gids, &nodes[i].reader_gid_seq);
    gids(in.nodes[i].writer_gids, &nodes[i].writer_gid_seq);
  }
}
bool FromWire(const Wire<msgs::ParticipantEntitiesInfo>::Type& in,
              msgs::ParticipantEntitiesInfo* out, std::string*) {
  auto gids = [](const dds_sequence_rmw_dds_common_msg_dds__Gid_& from) {
    std::vector<msgs::Gid> to(from._length);
    for (std::uint32_t i = 0; i < from._length; ++i) {
      std::copy(std::begin(from._buffer[i].data), std::end(from._buffer[i].data), to[i].begin());
    }
    return to;
  };
  std::copy(std::begin(in.gid.data), std::end(in.gid.data), out->gid.begin());
  out->nodes.resize(in.node_entities_info_seq._length);
  for (std::uint32_t i = 0; i < in.node_entities_info_seq._length; ++i) {
    const auto& node = in.node_entities_info_seq._buffer[i];
    msgs::NodeEntitiesInfo& to = out->nodes[i];
    to.node_namespace = FromCString(node.node_namespace);
    to.node_name = FromCString(node.node_name);
    to.reader_gids = gids(node.reader_gid_seq);
    to.writer_gids = gids(node.writer_gid_seq);
  }
  return true;
}

}  // namespace sigmaplan::transport::cyclonedds
