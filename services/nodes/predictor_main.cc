// sigmaplan-predictor: a rollout worker. Evaluates the sample ranges a
// RolloutRequest assigns to it (ECUT inside every rollout, samples
// regenerated from the counter RNG) and returns RolloutCosts; predicts the
// people along each committed Plan (AgentForecast and RViz markers).
#include <condition_variable>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

#include "planner/mppi.h"
#include "planner/rollout_worker.h"
#include "services/nodes/map_topic.h"
#include "services/nodes/markers.h"
#include "services/nodes/node.h"
#include "simulator/scenario.h"

namespace sigmaplan::nodes {
namespace {

constexpr const char* kRole = "predictor";
/// Forecast markers: an ellipse every kMarkerEvery steps; RViz drops them
/// kMarkerLifetimeNs after the last forecast (a stopped planner's vanish).
constexpr int kMarkerEvery = 10;
constexpr std::int64_t kMarkerLifetimeNs = 1'000'000'000;

class WorkerNode {
 public:
  WorkerNode(const PipelineConfig& config, std::string id)
      : config_(config),
        id_(std::move(id)),
        base_params_hash_(config.params_hash),
        base_params_(WorkerParams(config)),
        worker_(std::make_unique<RolloutWorker>(base_params_, config.scenario.predictor_model,
                                                config.scenario.obstacles)),
        participant_(MakeParticipant(config, kRole + std::string("_") + id_, &counters_)) {
    const auto& q = transport::kRos2Default;
    costs_ = participant_->CreateWriter<msgs::RolloutCosts>(
        participant_->Topic(topics::kRolloutCosts), transport::kRollout);
    status_ = participant_->CreateWriter<msgs::WorkerStatus>(
        participant_->Topic(topics::kWorkerStatus), q);
    forecast_ =
        participant_->CreateWriter<msgs::AgentForecast>(participant_->Topic(topics::kForecast), q);
    markers_ = participant_->CreateWriter<msgs::MarkerArray>(
        participant_->Topic(topics::kForecastMarkers), q);
    auto error = [this](const char* topic) { return MalformedCounter(Role(), &counters_, topic); };
    readers_.push_back(participant_->CreateReader<msgs::RolloutRequest>(
        participant_->Topic(topics::kRolloutRequest), transport::kRollout,
        [this](const msgs::RolloutRequest& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          if (request_) counters_.Add("requests_superseded");
          request_ = m;
          cv_.notify_all();
        },
        error(topics::kRolloutRequest)));
    // Plans (for forecasts) and maps on their own threads: a large or
    // flooded one delays no rollout request. Only the newest counts.
    readers_.push_back(participant_->CreateReader<msgs::PlanMsg>(
        participant_->Topic(topics::kPlan), transport::OnOwnThread(q, 1),
        [this](const msgs::PlanMsg& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          plan_ = m;
          cv_.notify_all();
        },
        error(topics::kPlan)));
    // The map of the scenario, if any: the same one from `map` changes nothing.
    if (config.scenario.grid) {
      map_newest_ = MapMessage(*config.scenario.grid, {0, config.planner.frame_id}, 0);
    }
    readers_.push_back(participant_->CreateReader<msgs::OccupancyGrid>(
        participant_->Topic(topics::kMap), transport::OnOwnThread(kMapQos, 1),
        [this](const msgs::OccupancyGrid& m) { OnMap(m); }, error(topics::kMap)));
  }

  // Readers first: their callbacks use the members declared after them.
  ~WorkerNode() {
    readers_.clear();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    map_cv_.notify_all();
    if (map_thread_.joinable()) map_thread_.join();
  }

  void Run() {
    {
      // Before the first shard: first-use costs out of the way (all samples,
      // so every buffer a shard may use is touched once).
      const std::int64_t t0 = SteadyNs();
      const int samples = worker_->params().mppi.samples;
      worker_->SetInput(StartInput(config_.scenario), 0, samples);
      costs_buffer_.resize(samples);
      RepairStats stats;
      // In chunks, so that a signal during a long warm-up is honoured.
      for (int begin = 0; begin < samples; begin += MppiPlanner::kWarmUpChunk) {
        if (g_stop.load()) {
          Log(Role(), "stopped", "signal during warm-up");
          return;
        }
        worker_->Evaluate(begin, std::min(begin + MppiPlanner::kWarmUpChunk, samples),
                          costs_buffer_.data(), &stats);
      }
      Log(Role(), "warmed_up", std::to_string((SteadyNs() - t0) / 1'000'000) + " ms");
    }
    Log(Role(), "started",
        "threads=" + std::to_string(config_.worker.threads) +
            " domain=" + std::to_string(config_.transport.domain_id));
    // Maps are built on a thread of their own (hundreds of milliseconds for
    // a building): the loop goes on with the old one meanwhile.
    map_thread_ = std::thread([this] { BuildMaps(); });
    std::int64_t next_status = 0;
    while (!g_stop.load()) {
      std::optional<msgs::RolloutRequest> request;
      std::optional<msgs::PlanMsg> plan;
      std::optional<BuiltMap> built;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        const std::int64_t wait = std::max<std::int64_t>(next_status - SteadyNs(), 0);
        cv_.wait_for(lock, std::chrono::nanoseconds(wait),
                     [this] { return request_ || plan_ || built_ || g_stop.load(); });
        request.swap(request_);
        plan.swap(plan_);
        built.swap(built_);
      }
      if (built) {
        TakeMap(std::move(*built));
        next_status = 0;  // the new hash at once
      }
      if (request) {
        // A request comes from the wire: whatever it holds, it must not end
        // the worker (the evaluators throw on what they cannot take).
        try {
          Evaluate(*request);
        } catch (const std::exception& e) {
          Reject("rejected_request", e.what());
        }
      }
      if (plan) Forecast(*plan);
      if (SteadyNs() >= next_status) {
        PublishStatus();
        next_status = SteadyNs() + config_.worker.status_period_ns;
      }
    }
    Log(Role(), "stopped", "signal");
  }

 private:
  static PlannerParams WorkerParams(const PipelineConfig& config) {
    PlannerParams p = config.scenario.planner;
    p.mppi.threads = config.worker.threads;
    return p;
  }
  std::string Role() const { return std::string(kRole) + "[" + id_ + "]"; }

  void Reject(const std::string& counter, const std::string& what) {
    CountRejection(Role(), &counters_, counter, what);
  }

  /// A map on `map`, checked as the planner checks it; built by BuildMaps.
  void OnMap(const msgs::OccupancyGrid& m) {
    if (const std::optional<MapRejection> r =
            CheckMap(m, config_.planner.frame_id, kMaxPositionCoordinate)) {
      Reject(r->counter, r->what);
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (map_newest_ && SameMap(*map_newest_, m)) {
      counters_.Add("maps_unchanged");
      return;
    }
    counters_.Add("maps_received");
    map_newest_ = m;
    map_ = m;  // a newer one replaces a map not yet built
    map_cv_.notify_all();
  }

  /// A map's walls (BuildMapWalls, as the planner makes them) and an
  /// evaluator on them, ready to take.
  struct BuiltMap {
    MapWalls walls;
    std::unique_ptr<RolloutWorker> worker;
    std::uint64_t params_hash;
    std::string description;
    std::int64_t build_ms;
  };

  /// The map thread: builds every map OnMap accepted (the newest when
  /// several came meanwhile) from the parameters as loaded, never from the
  /// loop's state.
  void BuildMaps() {
    while (true) {
      msgs::OccupancyGrid m;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        map_cv_.wait(lock, [this] { return map_ || stopping_; });
        if (stopping_) return;
        m = std::move(*map_);
        map_.reset();
      }
      try {
        const std::int64_t t0 = SteadyNs();
        BuiltMap built{BuildMapWalls(m, config_.scenario.walls), nullptr,
                       MapParamsHash(base_params_hash_, m), DescribeMap(m), 0};
        PlannerParams params = base_params_;
        params.cost.map = built.walls.field;
        built.worker = std::make_unique<RolloutWorker>(params, config_.scenario.predictor_model,
                                                       config_.scenario.obstacles);
        built.build_ms = (SteadyNs() - t0) / 1'000'000;
        std::lock_guard<std::mutex> lock(mutex_);
        built_ = std::move(built);  // a newer build replaces one not yet taken
        cv_.notify_all();
      } catch (const std::exception& e) {
        Reject("rejected_map_build", std::string("map not taken: ") + e.what());
      }
    }
  }

  /// From now on this worker evaluates on the built map, and its parameter
  /// hash is the planner's with the same map (MapParamsHash), so it gets
  /// shards again once the planner has taken the map too.
  void TakeMap(BuiltMap built) {
    worker_ = std::move(built.worker);
    config_.scenario.planner.cost.map = built.walls.field;
    config_.scenario.grid = built.walls.grid;
    config_.params_hash = built.params_hash;
    counters_.Add("maps_taken");
    Log(Role(), "map",
        "taken from map: " + built.description + " (built in " + std::to_string(built.build_ms) +
            " ms beside the loop); parameters hash " + std::to_string(config_.params_hash));
  }

  void Evaluate(const msgs::RolloutRequest& r) {
    const MppiParams& mppi = worker_->params().mppi;
    if (r.params_hash != config_.params_hash) {
      Reject("rejected_params_hash",
             "request with other parameters (hash " + std::to_string(r.params_hash) + ")");
      return;
    }
    if (static_cast<int>(r.samples) != mppi.samples || r.nominal.cols() != mppi.horizon) {
      Reject("rejected_request_shape", "request for " + std::to_string(r.samples) + " x " +
                                           std::to_string(r.nominal.cols()) + " samples");
      return;
    }
    if (!GoalFieldFits(worker_->params().cost, config_.scenario.obstacles, r.goal)) {
      Reject("rejected_request_goal", "goal too far from the obstacles for the geodesic grid");
      return;
    }
    if (r.path.cols() > kMaxLocalPathPoints || !r.path.allFinite()) {
      Reject("rejected_request_path", "local path of " + std::to_string(r.path.cols()) +
                                          " points (at most " +
                                          std::to_string(kMaxLocalPathPoints) + ", finite)");
      return;
    }
    // 1, or the standoff's gain of the same parameters (the hash matched).
    const double gain = worker_->params().cost.standoff.obstruction_gain;
    if (r.obstruction_scale != 1.0 &&
        !(worker_->params().cost.standoff.time > 0.0 && r.obstruction_scale == gain)) {
      std::ostringstream what;
      what << "obstruction scale " << r.obstruction_scale << " (1 or the standoff's " << gain
           << ")";
      Reject("rejected_request_obstruction_scale", what.str());
      return;
    }
    RolloutInput input{r.robot_state, {}, r.nominal, r.goal, r.seed, r.iteration, r.path};
    input.obstruction_scale = r.obstruction_scale;
    for (const msgs::AgentBeliefMsg& b : r.agents) {
      input.agents.push_back({b.position, b.covariance, b.velocity});
    }
    last_input_ = input;
    // One forecaster per iteration: the worker of the first shard.
    forecaster_ = !r.shards.empty() && r.shards.front().worker_id == id_;
    for (const msgs::RolloutShard& s : r.shards) {
      if (s.worker_id != id_) continue;
      if (!(s.begin < s.end && s.end <= r.samples)) {
        Reject("rejected_shard_range",
               "[" + std::to_string(s.begin) + ", " + std::to_string(s.end) + ")");
        continue;
      }
      if (WallNs() > r.deadline_ns) {
        counters_.Add("shards_past_deadline");  // the planner has covered it already
        continue;
      }
      const std::int64_t t0 = SteadyNs();
      worker_->SetInput(input, static_cast<int>(s.begin), static_cast<int>(s.end));
      costs_buffer_.resize(r.samples);
      RepairStats stats;
      worker_->Evaluate(static_cast<int>(s.begin), static_cast<int>(s.end), costs_buffer_.data(),
                        &stats);
      msgs::RolloutCosts out;
      out.header = {WallNs(), r.header.frame_id};
      out.iteration = r.iteration;
      out.worker_id = id_;
      out.params_hash = config_.params_hash;
      out.begin = s.begin;
      out.end = s.end;
      out.costs.assign(costs_buffer_.begin() + s.begin, costs_buffer_.begin() + s.end);
      out.jittered = static_cast<std::uint32_t>(stats.jittered);
      out.non_finite = static_cast<std::uint32_t>(stats.non_finite);
      out.compute_ns = SteadyNs() - t0;
      costs_->Write(out);
      ++shards_;
      samples_ += s.end - s.begin;
    }
  }

  void Forecast(const msgs::PlanMsg& plan) {
    // The plan's beliefs are those of its request (the same iteration).
    if (!forecaster_ || !last_input_ || last_input_->iteration != plan.iteration) return;
    const Eigen::Index horizon = last_input_->nominal.cols();
    if (plan.controls.cols() != horizon) {
      Reject("rejected_plan_shape", "plan " + std::to_string(plan.iteration) + " has " +
                                        std::to_string(plan.controls.cols()) +
                                        " controls; its request has horizon " +
                                        std::to_string(horizon));
      return;
    }
    RolloutEvaluator evaluator = worker_->reference();
    RolloutInput input = *last_input_;
    input.nominal = plan.controls;
    evaluator.SetInput(input);
    ControlSamples one;
    one.ux = plan.controls.row(0).array();
    one.uy = plan.controls.row(1).array();
    RolloutTrace trace;
    RepairStats stats;
    evaluator.EvaluateSample(one, 0, &trace, &stats);

    msgs::AgentForecast f;
    f.header = {WallNs(), plan.header.frame_id};
    f.iteration = plan.iteration;
    f.dt = plan.dt;
    const size_t agents = input.agents.size();
    for (size_t a = 0; a < agents; ++a) {
      msgs::AgentPrediction p;
      p.id = static_cast<std::uint32_t>(a);
      for (size_t k = 0; k < trace.agents.size(); ++k) {
        msgs::ForecastStep s;
        s.mean = trace.agents[k][a].mean;
        s.covariance = trace.agents[k][a].cov;
        if (k < trace.sigma_points.size()) {
          for (const Eigen::Vector2d& sp : trace.sigma_points[k][a]) s.sigma_points.push_back(sp);
        }
        s.min_lcb = k < trace.min_lcb.size() ? trace.min_lcb[k] : 0.0;
        p.steps.push_back(std::move(s));
      }
      f.agents.push_back(std::move(p));
    }
    // Markers on the clock of the detections the beliefs came from (the
    // simulator's or the tracker's: what RViz and tf2 look the frame up at).
    const msgs::Header marker_header{plan.detection_stamp_ns, plan.header.frame_id};
    const msgs::MarkerArray markers =
        ForecastMarkers(marker_header, f, kMarkerEvery, kMarkerLifetimeNs);
    forecast_->Write(f);
    markers_->Write(markers);
  }

  void PublishStatus() {
    msgs::WorkerStatus s;
    s.header = {WallNs(), ""};
    s.worker_id = id_;
    s.params_hash = config_.params_hash;
    s.threads = static_cast<std::uint32_t>(config_.worker.threads);
    s.shards_evaluated = shards_;
    s.samples_evaluated = samples_;
    s.counters = counters_.Snapshot();
    status_->Write(s);
  }

  PipelineConfig config_;
  std::string id_;
  // As loaded, for the map thread: taking a map changes config_'s hash,
  // planner cost and grid (never its walls, model or obstacles, which the
  // map thread reads).
  const std::uint64_t base_params_hash_;  ///< a map's hash is made on it
  const PlannerParams base_params_;
  std::unique_ptr<RolloutWorker> worker_;  ///< replaced when a map is taken
  Counters counters_;  // before the participant: its QoS events count here until it goes
  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<transport::Writer<msgs::RolloutCosts>> costs_;
  std::unique_ptr<transport::Writer<msgs::WorkerStatus>> status_;
  std::unique_ptr<transport::Writer<msgs::AgentForecast>> forecast_;
  std::unique_ptr<transport::Writer<msgs::MarkerArray>> markers_;
  std::vector<std::unique_ptr<transport::Reader>> readers_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<msgs::RolloutRequest> request_;
  std::optional<msgs::PlanMsg> plan_;
  std::condition_variable map_cv_;  ///< wakes the map thread
  bool stopping_{false};
  std::thread map_thread_;
  std::optional<msgs::OccupancyGrid> map_;         ///< to build
  std::optional<BuiltMap> built_;                  ///< to take
  std::optional<msgs::OccupancyGrid> map_newest_;  ///< the newest accepted (none: no map)
  std::optional<RolloutInput> last_input_;
  bool forecaster_{false};
  std::vector<double> costs_buffer_;
  std::uint64_t shards_{0};
  std::uint64_t samples_{0};
};

}  // namespace
}  // namespace sigmaplan::nodes

int main(int argc, char** argv) {
  using namespace sigmaplan::nodes;
  NodeArgs args = ParseNodeArgs(
      argc, argv, "predictor",
      "A rollout worker: evaluates the sample ranges of each sigmaplan/rollout_request assigned "
      "to --id (ECUT inside every rollout) and returns sigmaplan/rollout_costs; publishes "
      "sigmaplan/forecast and sigmaplan/forecast_markers along each committed plan.",
      {{"id", "NAME", "worker id, unique in the deployment", "", true}}, " --id w1");
  const std::string id = args.flags.Get("id");
  if (id.empty() || id.size() > sigmaplan::msgs::kMaxWorkerIdLength) {
    // Readers refuse longer ids (messages.h): the planner would never see it.
    std::cerr << "sigmaplan-predictor: --id must have 1 to " << sigmaplan::msgs::kMaxWorkerIdLength
              << " bytes, not " << id.size() << " (see --help)" << std::endl;
    return sigmaplan::tools::kExitUsage;
  }
  return RunRole("predictor", [&] {
    WorkerNode(args.config, args.flags.Get("id")).Run();
    return 0;
  });
}
