#include "services/transport/fastdds/fastdds_convert.h"

#include "services/transport/wire_common.h"

namespace sigmaplan::transport::fastdds {
namespace {

template <class WireTime>
void TimeToWire(std::int64_t ns, WireTime* t) {
  const wire::SecNanosec split = wire::SplitNs(ns);
  t->sec(split.sec);
  t->nanosec(split.nanosec);
}

template <class WireTime>
std::int64_t TimeFromWire(const WireTime& t) {
  return wire::JoinNs(t.sec(), t.nanosec());
}

template <class WireHeader>
void HeaderToWire(const msgs::Header& in, WireHeader* out) {
  TimeToWire(in.stamp_ns, &out->stamp());
  out->frame_id(in.frame_id);
}

template <class WireHeader>
void HeaderFromWire(const WireHeader& in, msgs::Header* out) {
  out->stamp_ns = TimeFromWire(in.stamp());
  out->frame_id = in.frame_id();
}

template <class WireVector>
void VectorToWire(const Eigen::Vector3d& v, WireVector* out) {
  out->x(v.x());
  out->y(v.y());
  out->z(v.z());
}

template <class WireVector>
Eigen::Vector3d VectorFromWire(const WireVector& v) {
  return {v.x(), v.y(), v.z()};
}

template <class WirePose>
void PoseToWire(const msgs::Pose2& in, WirePose* out) {
  out->position().x(in.x);
  out->position().y(in.y);
  out->position().z(0.0);
  out->orientation().x(0.0);
  out->orientation().y(0.0);
  out->orientation().z(wire::QuaternionZ(in.yaw));
  out->orientation().w(wire::QuaternionW(in.yaw));
}

template <class WirePose>
msgs::Pose2 PoseFromWire(const WirePose& in) {
  const auto& q = in.orientation();
  return {in.position().x(), in.position().y(), wire::YawOf(q.x(), q.y(), q.z(), q.w())};
}

template <class WireTwist>
void TwistToWire(const msgs::Twist& in, WireTwist* out) {
  VectorToWire(in.linear, &out->linear());
  VectorToWire(in.angular, &out->angular());
}

template <class WireTwist>
msgs::Twist TwistFromWire(const WireTwist& in) {
  return {VectorFromWire(in.linear()), VectorFromWire(in.angular())};
}

template <class Array>
void Matrix2ToArray(const Eigen::Matrix2d& m, Array* a) {
  (*a)[0] = m(0, 0);
  (*a)[1] = m(0, 1);
  (*a)[2] = m(1, 0);
  (*a)[3] = m(1, 1);
}

template <class Array>
Eigen::Matrix2d Matrix2FromArray(const Array& a) {
  Eigen::Matrix2d m;
  m << a[0], a[1], a[2], a[3];
  return m;
}

template <class Array, int N>
void VectorToArray(const Eigen::Matrix<double, N, 1>& v, Array* a) {
  for (int i = 0; i < N; ++i) (*a)[i] = v[i];
}

template <int N, class Array>
Eigen::Matrix<double, N, 1> VectorFromArray(const Array& a) {
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = a[i];
  return v;
}

/// rows x cols matrix <-> column-major sequence.
template <int Rows>
std::vector<double> MatrixToSequence(const Eigen::Matrix<double, Rows, Eigen::Dynamic>& m) {
  return std::vector<double>(m.data(), m.data() + m.size());
}

template <int Rows>
bool MatrixFromSequence(const std::vector<double>& s, const char* field,
                        Eigen::Matrix<double, Rows, Eigen::Dynamic>* m, std::string* error) {
  if (!wire::CheckRows(s.size(), Rows, field, error)) return false;
  *m = Eigen::Map<const Eigen::Matrix<double, Rows, Eigen::Dynamic>>(
      s.data(), Rows, static_cast<Eigen::Index>(s.size() / Rows));
  return true;
}

template <class WireCounter>
void CountersToWire(const std::vector<msgs::Counter>& in, std::vector<WireCounter>* out) {
  out->resize(in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    (*out)[i].name(in[i].name);
    (*out)[i].count(in[i].count);
  }
}

template <class WireCounter>
std::vector<msgs::Counter> CountersFromWire(const std::vector<WireCounter>& in) {
  std::vector<msgs::Counter> out(in.size());
  for (size_t i = 0; i < in.size(); ++i) out[i] = {in[i].name(), in[i].count()};
  return out;
}

template <class WireBelief>
void BeliefToWire(const msgs::AgentBeliefMsg& in, WireBelief* out) {
  out->id(in.id);
  VectorToArray(in.position, &out->position());
  Matrix2ToArray(in.covariance, &out->position_covariance());
  VectorToArray(in.velocity, &out->velocity());
  out->last_seen_ns(in.last_seen_ns);
}

template <class WireBelief>
msgs::AgentBeliefMsg BeliefFromWire(const WireBelief& in) {
  msgs::AgentBeliefMsg b;
  b.id = in.id();
  b.position = VectorFromArray<2>(in.position());
  b.covariance = Matrix2FromArray(in.position_covariance());
  b.velocity = VectorFromArray<2>(in.velocity());
  b.last_seen_ns = in.last_seen_ns();
  return b;
}

template <class WireBelief>
void BeliefsToWire(const std::vector<msgs::AgentBeliefMsg>& in, std::vector<WireBelief>* out) {
  out->resize(in.size());
  for (size_t i = 0; i < in.size(); ++i) BeliefToWire(in[i], &(*out)[i]);
}

template <class WireBelief>
std::vector<msgs::AgentBeliefMsg> BeliefsFromWire(const std::vector<WireBelief>& in) {
  std::vector<msgs::AgentBeliefMsg> out;
  out.reserve(in.size());
  for (const auto& b : in) out.push_back(BeliefFromWire(b));
  return out;
}

}  // namespace

// ---- ROS 2 standard types ----

void ToWire(const msgs::Twist& in, Wire<msgs::Twist>::Type* out) { TwistToWire(in, out); }
bool FromWire(const Wire<msgs::Twist>::Type& in, msgs::Twist* out, std::string*) {
  *out = TwistFromWire(in);
  return true;
}

void ToWire(const msgs::PoseStamped& in, Wire<msgs::PoseStamped>::Type* out) {
  HeaderToWire(in.header, &out->header());
  PoseToWire(in.pose, &out->pose());
}
bool FromWire(const Wire<msgs::PoseStamped>::Type& in, msgs::PoseStamped* out, std::string*) {
  HeaderFromWire(in.header(), &out->header);
  out->pose = PoseFromWire(in.pose());
  return true;
}

void ToWire(const msgs::Odometry& in, Wire<msgs::Odometry>::Type* out) {
  HeaderToWire(in.header, &out->header());
  out->child_frame_id(in.child_frame_id);
  PoseToWire(in.pose, &out->pose().pose());
  out->pose().covariance().fill(0.0);
  TwistToWire(in.twist, &out->twist().twist());
  out->twist().covariance().fill(0.0);
}
bool FromWire(const Wire<msgs::Odometry>::Type& in, msgs::Odometry* out, std::string*) {
  HeaderFromWire(in.header(), &out->header);
  out->child_frame_id = in.child_frame_id();
  out->pose = PoseFromWire(in.pose().pose());
  out->twist = TwistFromWire(in.twist().twist());
  return true;
}

void ToWire(const msgs::Path& in, Wire<msgs::Path>::Type* out) {
  HeaderToWire(in.header, &out->header());
  out->poses().resize(in.poses.size());
  for (size_t i = 0; i < in.poses.size(); ++i) ToWire(in.poses[i], &out->poses()[i]);
}
bool FromWire(const Wire<msgs::Path>::Type& in, msgs::Path* out, std::string* error) {
  if (!wire::CheckPathPoses(in.poses().size(), msgs::kMaxPathPoses, error)) return false;
  HeaderFromWire(in.header(), &out->header);
  out->poses.resize(in.poses().size());
  for (size_t i = 0; i < in.poses().size(); ++i) FromWire(in.poses()[i], &out->poses[i], error);
  return true;
}

void ToWire(const msgs::OccupancyGrid& in, Wire<msgs::OccupancyGrid>::Type* out) {
  HeaderToWire(in.header, &out->header());
  TimeToWire(in.map_load_time_ns, &out->info().map_load_time());
  out->info().resolution(in.resolution);
  out->info().width(in.width);
  out->info().height(in.height);
  PoseToWire(in.origin, &out->info().origin());
  out->data(in.data);
}
bool FromWire(const Wire<msgs::OccupancyGrid>::Type& in, msgs::OccupancyGrid* out,
              std::string* error) {
  const auto& info = in.info();
  if (!wire::CheckGridShape(info.width(), info.height(), in.data().size(), error)) return false;
  HeaderFromWire(in.header(), &out->header);
  out->map_load_time_ns = TimeFromWire(info.map_load_time());
  out->resolution = info.resolution();
  out->width = info.width();
  out->height = info.height();
  out->origin = PoseFromWire(info.origin());
  out->data = in.data();
  return true;
}

void ToWire(const msgs::Clock& in, Wire<msgs::Clock>::Type* out) {
  TimeToWire(in.clock_ns, &out->clock());
}
bool FromWire(const Wire<msgs::Clock>::Type& in, msgs::Clock* out, std::string*) {
  out->clock_ns = TimeFromWire(in.clock());
  return true;
}

void ToWire(const msgs::MarkerArray& in, Wire<msgs::MarkerArray>::Type* out) {
  out->markers().resize(in.markers.size());
  for (size_t i = 0; i < in.markers.size(); ++i) {
    const msgs::Marker& m = in.markers[i];
    auto& w = out->markers()[i];
    HeaderToWire(m.header, &w.header());
    w.ns(m.ns);
    w.id(m.id);
    w.type(m.type);
    w.action(m.action);
    PoseToWire(msgs::Pose2{m.position.x(), m.position.y(), m.yaw}, &w.pose());
    w.pose().position().z(m.position.z());
    VectorToWire(m.scale, &w.scale());
    w.color().r(m.color[0]);
    w.color().g(m.color[1]);
    w.color().b(m.color[2]);
    w.color().a(m.color[3]);
    TimeToWire(m.lifetime_ns, &w.lifetime());
    w.frame_locked(false);
    w.points().resize(m.points.size());
    for (size_t p = 0; p < m.points.size(); ++p) VectorToWire(m.points[p], &w.points()[p]);
  }
}
bool FromWire(const Wire<msgs::MarkerArray>::Type& in, msgs::MarkerArray* out, std::string*) {
  out->markers.resize(in.markers().size());
  for (size_t i = 0; i < in.markers().size(); ++i) {
    const auto& w = in.markers()[i];
    msgs::Marker& m = out->markers[i];
    HeaderFromWire(w.header(), &m.header);
    m.ns = w.ns();
    m.id = w.id();
    m.type = w.type();
    m.action = w.action();
    const msgs::Pose2 pose = PoseFromWire(w.pose());
    m.position = {pose.x, pose.y, w.pose().position().z()};
    m.yaw = pose.yaw;
    m.scale = VectorFromWire(w.scale());
    m.color = {w.color().r(), w.color().g(), w.color().b(), w.color().a()};
    m.lifetime_ns = TimeFromWire(w.lifetime());
    m.points.clear();
    for (const auto& p : w.points()) m.points.push_back(VectorFromWire(p));
  }
  return true;
}

// ---- sigmaplan_msgs ----

void ToWire(const msgs::AgentDetections& in, Wire<msgs::AgentDetections>::Type* out) {
  HeaderToWire(in.header, &out->header());
  out->detections().resize(in.detections.size());
  for (size_t i = 0; i < in.detections.size(); ++i) {
    const msgs::AgentDetection& d = in.detections[i];
    auto& w = out->detections()[i];
    w.id(d.id);
    w.position().x(d.position.x());
    w.position().y(d.position.y());
    w.position().z(0.0);
    w.has_covariance(d.has_covariance);
    Matrix2ToArray(d.covariance, &w.covariance());
  }
}
bool FromWire(const Wire<msgs::AgentDetections>::Type& in, msgs::AgentDetections* out,
              std::string*) {
  HeaderFromWire(in.header(), &out->header);
  out->detections.resize(in.detections().size());
  for (size_t i = 0; i < in.detections().size(); ++i) {
    const auto& w = in.detections()[i];
    msgs::AgentDetection& d = out->detections[i];
    d.id = w.id();
    d.position = {w.position().x(), w.position().y()};
    d.has_covariance = w.has_covariance();
    d.covariance = Matrix2FromArray(w.covariance());
  }
  return true;
}

void ToWire(const msgs::AgentBeliefs& in, Wire<msgs::AgentBeliefs>::Type* out) {
  HeaderToWire(in.header, &out->header());
  out->detection_stamp_ns(in.detection_stamp_ns);
  BeliefsToWire(in.agents, &out->agents());
}
bool FromWire(const Wire<msgs::AgentBeliefs>::Type& in, msgs::AgentBeliefs* out, std::string*) {
  HeaderFromWire(in.header(), &out->header);
  out->detection_stamp_ns = in.detection_stamp_ns();
  out->agents = BeliefsFromWire(in.agents());
  return true;
}

void ToWire(const msgs::RolloutRequest& in, Wire<msgs::RolloutRequest>::Type* out) {
  HeaderToWire(in.header, &out->header());
  out->iteration(in.iteration);
  out->seed(in.seed);
  out->params_hash(in.params_hash);
  out->deadline_ns(in.deadline_ns);
  out->samples(in.samples);
  VectorToArray(in.robot_state, &out->robot_state());
  VectorToArray(in.goal, &out->goal());
  out->nominal(MatrixToSequence<2>(in.nominal));
  BeliefsToWire(in.agents, &out->agents());
  out->shards().resize(in.shards.size());
  for (size_t i = 0; i < in.shards.size(); ++i) {
    out->shards()[i].worker_id(in.shards[i].worker_id);
    out->shards()[i].begin(in.shards[i].begin);
    out->shards()[i].end(in.shards[i].end);
  }
  out->path(MatrixToSequence<2>(in.path));
  out->obstruction_scale(in.obstruction_scale);
}
bool FromWire(const Wire<msgs::RolloutRequest>::Type& in, msgs::RolloutRequest* out,
              std::string* error) {
  HeaderFromWire(in.header(), &out->header);
  out->iteration = in.iteration();
  out->seed = in.seed();
  out->params_hash = in.params_hash();
  out->deadline_ns = in.deadline_ns();
  out->samples = in.samples();
  out->robot_state = VectorFromArray<3>(in.robot_state());
  out->goal = VectorFromArray<2>(in.goal());
  if (!MatrixFromSequence<2>(in.nominal(), "nominal", &out->nominal, error)) return false;
  out->agents = BeliefsFromWire(in.agents());
  out->shards.clear();
  for (const auto& s : in.shards()) {
    if (!wire::CheckWorkerId(s.worker_id(), msgs::kMaxWorkerIdLength, "a shard's worker_id",
                             error)) {
      return false;
    }
    out->shards.push_back({s.worker_id(), s.begin(), s.end()});
  }
  out->obstruction_scale = in.obstruction_scale();
  return MatrixFromSequence<2>(in.path(), "path", &out->path, error);
}

void ToWire(const msgs::RolloutCosts& in, Wire<msgs::RolloutCosts>::Type* out) {
  HeaderToWire(in.header, &out->header());
  out->iteration(in.iteration);
  out->worker_id(in.worker_id);
  out->params_hash(in.params_hash);
  out->begin(in.begin);
  out->end(in.end);
  out->costs(in.costs);
  out->jittered(in.jittered);
  out->non_finite(in.non_finite);
  out->compute_ns(in.compute_ns);
}
bool FromWire(const Wire<msgs::RolloutCosts>::Type& in, msgs::RolloutCosts* out,
              std::string* error) {
  if (!wire::CheckWorkerId(in.worker_id(), msgs::kMaxWorkerIdLength, "worker_id", error)) {
    return false;
  }
  HeaderFromWire(in.header(), &out->header);
  out->iteration = in.iteration();
  out->worker_id = in.worker_id();
  out->params_hash = in.params_hash();
  out->begin = in.begin();
  out->end = in.end();
  out->costs = in.costs();
  out->jittered = in.jittered();
  out->non_finite = in.non_finite();
  out->compute_ns = in.compute_ns();
  return true;
}

void ToWire(const msgs::AgentForecast& in, Wire<msgs::AgentForecast>::Type* out) {
  HeaderToWire(in.header, &out->header());
  out->iteration(in.iteration);
  out->dt(in.dt);
  out->agents().resize(in.agents.size());
  for (size_t a = 0; a < in.agents.size(); ++a) {
    auto& wa = out->agents()[a];
    wa.id(in.agents[a].id);
    wa.steps().resize(in.agents[a].steps.size());
    for (size_t k = 0; k < in.agents[a].steps.size(); ++k) {
      const msgs::ForecastStep& s = in.agents[a].steps[k];
      auto& ws = wa.steps()[k];
      VectorToArray(s.mean, &ws.mean());
      Matrix2ToArray(s.covariance, &ws.covariance());
      ws.sigma_points().clear();
      for (const Eigen::Vector2d& p : s.sigma_points) {
        ws.sigma_points().push_back(p.x());
        ws.sigma_points().push_back(p.y());
      }
      ws.min_lcb(s.min_lcb);
    }
  }
}
bool FromWire(const Wire<msgs::AgentForecast>::Type& in, msgs::AgentForecast* out,
              std::string* error) {
  HeaderFromWire(in.header(), &out->header);
  out->iteration = in.iteration();
  out->dt = in.dt();
  out->agents.resize(in.agents().size());
  for (size_t a = 0; a < in.agents().size(); ++a) {
    const auto& wa = in.agents()[a];
    out->agents[a].id = wa.id();
    out->agents[a].steps.resize(wa.steps().size());
    for (size_t k = 0; k < wa.steps().size(); ++k) {
      const auto& ws = wa.steps()[k];
      msgs::ForecastStep& s = out->agents[a].steps[k];
      s.mean = VectorFromArray<2>(ws.mean());
      s.covariance = Matrix2FromArray(ws.covariance());
      Eigen::Matrix2Xd points;
      if (!MatrixFromSequence<2>(ws.sigma_points(), "sigma_points", &points, error)) return false;
      s.sigma_points.clear();
      for (Eigen::Index i = 0; i < points.cols(); ++i) s.sigma_points.push_back(points.col(i));
      s.min_lcb = ws.min_lcb();
    }
  }
  return true;
}

void ToWire(const msgs::PlanMsg& in, Wire<msgs::PlanMsg>::Type* out) {
  HeaderToWire(in.header, &out->header());
  out->iteration(in.iteration);
  out->detection_stamp_ns(in.detection_stamp_ns);
  out->dt(in.dt);
  VectorToArray(in.robot_state, &out->robot_state());
  out->controls(MatrixToSequence<2>(in.controls));
  out->states(MatrixToSequence<3>(in.states));
  out->min_cost(in.min_cost);
  out->effective_samples(in.effective_samples);
}
bool FromWire(const Wire<msgs::PlanMsg>::Type& in, msgs::PlanMsg* out, std::string* error) {
  HeaderFromWire(in.header(), &out->header);
  out->iteration = in.iteration();
  out->detection_stamp_ns = in.detection_stamp_ns();
  out->dt = in.dt();
  out->robot_state = VectorFromArray<3>(in.robot_state());
  out->min_cost = in.min_cost();
  out->effective_samples = in.effective_samples();
  return MatrixFromSequence<2>(in.controls(), "controls", &out->controls, error) &&
         MatrixFromSequence<3>(in.states(), "states", &out->states, error) &&
         wire::CheckPlanShape(out->controls.cols(), out->states.cols(), error);
}

void ToWire(const msgs::PlannerStatus& in, Wire<msgs::PlannerStatus>::Type* out) {
  HeaderToWire(in.header, &out->header());
  out->iteration(in.iteration);
  out->state(in.state);
  out->reason(in.reason);
  out->detection_stamp_ns(in.detection_stamp_ns);
  out->iteration_ns(in.iteration_ns);
  out->samples(in.samples);
  out->samples_local(in.samples_local);
  out->samples_remote(in.samples_remote);
  out->missed_periods(in.missed_periods);
  out->workers().resize(in.workers.size());
  for (size_t i = 0; i < in.workers.size(); ++i) {
    const msgs::WorkerHealth& h = in.workers[i];
    auto& w = out->workers()[i];
    w.worker_id(h.worker_id);
    w.alive(h.alive);
    w.shards_assigned(h.shards_assigned);
    w.shards_returned(h.shards_returned);
    w.shards_late(h.shards_late);
  }
  CountersToWire(in.counters, &out->counters());
}
bool FromWire(const Wire<msgs::PlannerStatus>::Type& in, msgs::PlannerStatus* out,
              std::string* error) {
  HeaderFromWire(in.header(), &out->header);
  out->iteration = in.iteration();
  out->state = in.state();
  out->reason = in.reason();
  out->detection_stamp_ns = in.detection_stamp_ns();
  out->iteration_ns = in.iteration_ns();
  out->samples = in.samples();
  out->samples_local = in.samples_local();
  out->samples_remote = in.samples_remote();
  out->missed_periods = in.missed_periods();
  out->workers.clear();
  for (const auto& w : in.workers()) {
    if (!wire::CheckWorkerId(w.worker_id(), msgs::kMaxWorkerIdLength, "a worker's worker_id",
                             error)) {
      return false;
    }
    out->workers.push_back(
        {w.worker_id(), w.alive(), w.shards_assigned(), w.shards_returned(), w.shards_late()});
  }
  out->counters = CountersFromWire(in.counters());
  return true;
}

void ToWire(const msgs::WorkerStatus& in, Wire<msgs::WorkerStatus>::Type* out) {
  HeaderToWire(in.header, &out->header());
  out->worker_id(in.worker_id);
  out->params_hash(in.params_hash);
  out->threads(in.threads);
  out->shards_evaluated(in.shards_evaluated);
  out->samples_evaluated(in.samples_evaluated);
  CountersToWire(in.counters, &out->counters());
}
bool FromWire(const Wire<msgs::WorkerStatus>::Type& in, msgs::WorkerStatus* out,
              std::string* error) {
  if (!wire::CheckWorkerId(in.worker_id(), msgs::kMaxWorkerIdLength, "worker_id", error)) {
    return false;
  }
  HeaderFromWire(in.header(), &out->header);
  out->worker_id = in.worker_id();
  out->params_hash = in.params_hash();
  out->threads = in.threads();
  out->shards_evaluated = in.shards_evaluated();
  out->samples_evaluated = in.samples_evaluated();
  out->counters = CountersFromWire(in.counters());
  return true;
}

void ToWire(const msgs::EstimatorStatus& in, Wire<msgs::EstimatorStatus>::Type* out) {
  HeaderToWire(in.header, &out->header());
  out->tracks(in.tracks);
  out->detections_accepted(in.detections_accepted);
  CountersToWire(in.counters, &out->counters());
}
bool FromWire(const Wire<msgs::EstimatorStatus>::Type& in, msgs::EstimatorStatus* out,
              std::string*) {
  HeaderFromWire(in.header(), &out->header);
  out->tracks = in.tracks();
  out->detections_accepted = in.detections_accepted();
  out->counters = CountersFromWire(in.counters());
  return true;
}

void ToWire(const msgs::AgentStates& in, Wire<msgs::AgentStates>::Type* out) {
  HeaderToWire(in.header, &out->header());
  out->agents().resize(in.agents.size());
  for (size_t i = 0; i < in.agents.size(); ++i) {
    out->agents()[i].id(in.agents[i].id);
    VectorToArray(in.agents[i].position, &out->agents()[i].position());
    VectorToArray(in.agents[i].velocity, &out->agents()[i].velocity());
  }
}
bool FromWire(const Wire<msgs::AgentStates>::Type& in, msgs::AgentStates* out, std::string*) {
  HeaderFromWire(in.header(), &out->header);
  out->agents.clear();
  for (const auto& a : in.agents()) {
    out->agents.push_back(
        {a.id(), VectorFromArray<2>(a.position()), VectorFromArray<2>(a.velocity())});
  }
  return true;
}

// ---- tf2_msgs ----

void ToWire(const msgs::TfMessage& in, Wire<msgs::TfMessage>::Type* out) {
  out->transforms().resize(in.transforms.size());
  for (std::size_t i = 0; i < in.transforms.size(); ++i) {
    const msgs::TransformStamped& t = in.transforms[i];
    auto& w = out->transforms()[i];
    HeaderToWire(t.header, &w.header());
    w.child_frame_id(t.child_frame_id);
    w.transform().translation().x(t.transform.x);
    w.transform().translation().y(t.transform.y);
    w.transform().translation().z(0.0);
    w.transform().rotation().x(0.0);
    w.transform().rotation().y(0.0);
    w.transform().rotation().z(wire::QuaternionZ(t.transform.yaw));
    w.transform().rotation().w(wire::QuaternionW(t.transform.yaw));
  }
}
bool FromWire(const Wire<msgs::TfMessage>::Type& in, msgs::TfMessage* out, std::string*) {
  out->transforms.resize(in.transforms().size());
  for (std::size_t i = 0; i < in.transforms().size(); ++i) {
    const auto& w = in.transforms()[i];
    msgs::TransformStamped& t = out->transforms[i];
    HeaderFromWire(w.header(), &t.header);
    t.child_frame_id = w.child_frame_id();
    const auto& q = w.transform().rotation();
    t.transform = {w.transform().translation().x(), w.transform().translation().y(),
                   wire::YawOf(q.x(), q.y(), q.z(), q.w())};
  }
  return true;
}

// ---- rmw_dds_common ----

void ToWire(const msgs::ParticipantEntitiesInfo& in,
            Wire<msgs::ParticipantEntitiesInfo>::Type* out) {
  auto gids = [](const std::vector<msgs::Gid>& from,
                 std::vector<rmw_dds_common::msg::dds_::Gid_>* to) {
    to->resize(from.size());
    for (std::size_t i = 0; i < from.size(); ++i) (*to)[i].data(from[i]);
  };
  out->gid().data(in.gid);
  out->node_entities_info_seq().resize(in.nodes.size());
  for (std::size_t i = 0; i < in.nodes.size(); ++i) {
    auto& node = out->node_entities_info_seq()[i];
    node.node_namespace(in.nodes[i].node_namespace);
    node.node_name(in.nodes[i].node_name);
    gids(in.nodes[i].reader_gids, &node.reader_gid_seq());
    gids(in.nodes[i].writer_gids, &node.writer_gid_seq());
  }
}
bool FromWire(const Wire<msgs::ParticipantEntitiesInfo>::Type& in,
              msgs::ParticipantEntitiesInfo* out, std::string*) {
  auto gids = [](const std::vector<rmw_dds_common::msg::dds_::Gid_>& from) {
    std::vector<msgs::Gid> to(from.size());
    for (std::size_t i = 0; i < from.size(); ++i) to[i] = from[i].data();
    return to;
  };
  out->gid = in.gid().data();
  out->nodes.clear();
  for (const auto& node : in.node_entities_info_seq()) {
    out->nodes.push_back({node.node_namespace().to_string(), node.node_name().to_string(),
                          gids(node.reader_gid_seq()), gids(node.writer_gid_seq())});
  }
  return true;
}

}  // namespace sigmaplan::transport::fastdds
