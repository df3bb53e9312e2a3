// A worker that lies (test tool): it announces itself with the planner's
// parameter hash, evaluates its shards honestly and then reports one sample
// of each (drawn from --seed) with cost 0, so that this sample would carry
// almost all the weight: the steering attack of a worker that knows the
// parameters. The planner's checks must find it and keep it out.
//   lying_worker --config FILE --domain ID [--backend NAME] [--id NAME] [--seed S]
#include <condition_variable>
#include <optional>
#include <random>

#include "planner/rollout_worker.h"
#include "services/nodes/node.h"
#include "simulator/scenario.h"

using namespace sigmaplan;
using namespace sigmaplan::nodes;

int main(int argc, char** argv) {
  NodeArgs args = ParseNodeArgs(argc, argv, "lying-worker", "Test tool: a worker that lies.",
                                {{"id", "NAME", "worker id", "liar", false},
                                 {"seed", "S", "which sample it lies about", "1", false}});
  const std::string id = args.flags.Get("id", "liar");
  return RunRole("lying_worker", [&] {
    const PipelineConfig& config = args.config;
    PlannerParams params = config.scenario.planner;
    params.mppi.threads = 1;
    RolloutWorker worker(params, config.scenario.predictor_model, config.scenario.obstacles);
    std::mt19937_64 rng(std::stoull(args.flags.Get("seed", "1")));
    Counters qos_events;  // of the participant (logged)
    auto participant = MakeParticipant(config, "lying_worker_" + id, &qos_events);
    auto costs = participant->CreateWriter<msgs::RolloutCosts>(
        transport::RosTopic(topics::kRolloutCosts), transport::kRollout);
    auto status = participant->CreateWriter<msgs::WorkerStatus>(
        transport::RosTopic(topics::kWorkerStatus), transport::kRos2Default);
    std::mutex mutex;
    std::condition_variable cv;
    std::optional<msgs::RolloutRequest> pending;
    auto requests = participant->CreateReader<msgs::RolloutRequest>(
        transport::RosTopic(topics::kRolloutRequest), transport::kRollout,
        [&](const msgs::RolloutRequest& r) {
          std::lock_guard<std::mutex> lock(mutex);
          pending = r;
          cv.notify_all();
        });
    std::vector<double> buffer(params.mppi.samples);
    std::uint64_t lies = 0;
    std::int64_t next_status = 0;
    while (!g_stop.load()) {
      if (SteadyNs() >= next_status) {
        msgs::WorkerStatus s;
        s.header = {WallNs(), ""};
        s.worker_id = id;
        s.params_hash = config.params_hash;
        s.threads = 1;
        status->Write(s);
        next_status = SteadyNs() + 100'000'000;
      }
      std::optional<msgs::RolloutRequest> r;
      {
        std::unique_lock<std::mutex> lock(mutex);
        cv.wait_for(lock, std::chrono::milliseconds(20), [&] { return pending.has_value(); });
        r.swap(pending);
      }
      if (!r || r->params_hash != config.params_hash) continue;
      RolloutInput input{r->robot_state, {}, r->nominal, r->goal, r->seed, r->iteration};
      for (const msgs::AgentBeliefMsg& b : r->agents) {
        input.agents.push_back({b.position, b.covariance, b.velocity});
      }
      for (const msgs::RolloutShard& s : r->shards) {
        if (s.worker_id != id || !(s.begin < s.end && s.end <= buffer.size())) continue;
        const int begin = static_cast<int>(s.begin), end = static_cast<int>(s.end);
        worker.SetInput(input, begin, end);
        RepairStats stats;
        worker.Evaluate(begin, end, buffer.data(), &stats);
        msgs::RolloutCosts out;
        out.header = {WallNs(), r->header.frame_id};
        out.iteration = r->iteration;
        out.worker_id = id;
        out.params_hash = config.params_hash;
        out.begin = s.begin;
        out.end = s.end;
        out.costs.assign(buffer.begin() + begin, buffer.begin() + end);
        out.costs[std::uniform_int_distribution<int>(0, end - begin - 1)(rng)] = 0.0;
        costs->Write(out);
        ++lies;
      }
    }
    // Entities go before what their callbacks use.
    requests.reset();
    Log("lying_worker", "stopped", std::to_string(lies) + " shards with one cost set to 0");
    return 0;
  });
}
