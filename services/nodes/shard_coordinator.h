// The planner's side of its rollout workers, without DDS: which workers
// are alive, which samples each one evaluates this iteration, which shards
// came back in time, and which the planner must evaluate itself
// (docs/ARCHITECTURE.md, "Workers"). Every method takes the time (a steady
// clock in nanoseconds), so the logic runs on a fake clock in tests; the
// planner node only wires it to the topics and evaluates.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace sigmaplan::nodes {

/// A participant: the 12-byte prefix of its GUIDs; zero: not known.
using ParticipantId = std::array<std::uint8_t, 12>;

struct ShardCoordinatorParams {
  std::int64_t worker_timeout_ns{500'000'000};  ///< no status for this long: not alive
  std::int64_t shard_deadline_ns{30'000'000};   ///< after the request
  std::int64_t worker_backoff_ns{10'000'000'000};  ///< no shards after a wrong cost
  bool evaluate_locally{true};  ///< the planner takes a share of its own
  std::uint64_t params_hash{0};  ///< the planner's: a worker with another is not used
  int lanes{1};                  ///< shard sizes are multiples of it (but the last)
};

/// What the planner's status reports of one worker.
struct WorkerRecord {
  std::string id;
  bool alive{false};
  std::uint64_t shards_assigned{0};
  std::uint64_t shards_returned{0};  ///< in time (or waited for)
  std::uint64_t shards_late{0};      ///< evaluated by the planner instead
};

/// Samples [begin, end) for worker `worker_id`.
struct ShardAssignment {
  std::string worker_id;
  int begin{0};
  int end{0};
};

class ShardCoordinator {
 public:
  static constexpr std::size_t kMaxWorkers = 64;  ///< known workers (alive or not) at most
  static constexpr int kForgetTimeouts = 20;      ///< silent this many timeouts: forgotten
  static constexpr double kAverageWeight = 0.2;   ///< of the newest round trip in its average

  explicit ShardCoordinator(const ShardCoordinatorParams& params) : params_(params) {}

  // ---- workers ----

  enum class StatusVerdict {
    kAccepted,
    kTableFull,  ///< a new id with kMaxWorkers known: refused
    kIdInUse,    ///< the id is alive on another participant: refused
  };
  /// A worker's status: `params_hash` is the parameters it evaluates with.
  /// An id belongs to the participant that used it first while it is
  /// alive; a zero `from` (not known) matches any.
  StatusVerdict OnStatus(const std::string& id, const ParticipantId& from,
                         std::uint64_t params_hash, std::int64_t now);
  /// The participant using `id` (zero: none known) and the parameters'
  /// hash of its last status (none: not known).
  ParticipantId OwnerOf(const std::string& id) const;
  std::optional<std::uint64_t> ParamsHashOf(const std::string& id) const;
  /// The planner's parameters changed (a map from `map`): from the next
  /// Assign on, only workers whose status has `params_hash` get shards, and
  /// only costs with it are accepted. Between two iterations.
  void SetParamsHash(std::uint64_t params_hash) { params_.params_hash = params_hash; }

  struct Change {
    std::string id;
    bool alive{false};
  };
  /// Liveness at `now` (heard within the timeout, with the planner's
  /// parameters); forgets long-silent workers. Returns who went up or down.
  std::vector<Change> Update(std::int64_t now);
  /// A worker whose costs were wrong: no shards until now + backoff.
  void Exclude(const std::string& id, std::int64_t now);
  std::vector<WorkerRecord> Workers() const;

  // ---- one iteration ----

  /// Splits `samples` into one shard per live, not excluded worker (in id
  /// order) and, with evaluate_locally or no worker, a share for the
  /// planner from local_begin() on. Starts the iteration's bookkeeping
  /// (replacing any unfinished one) when a shard was assigned.
  std::vector<ShardAssignment> Assign(std::uint32_t iteration, int samples, std::int64_t now);
  int local_begin() const { return local_begin_; }
  /// Whether shards of this iteration are out.
  bool pending() const { return pending_.has_value(); }
  bool all_returned() const;
  std::int64_t deadline_ns() const;

  enum class CostsVerdict {
    kAccepted,
    kOldIteration,      ///< not the pending iteration
    kOtherParticipant,  ///< from another participant than the id's
    kMismatch,          ///< not a shard of the request, or other parameters or size
    kTaken,             ///< already done, or taken over by the planner (late)
  };
  /// Costs of samples [begin, end) from `worker_id` (`count` values). On
  /// kAccepted the shard is done and *round_trip_ns is its round trip.
  CostsVerdict OnCosts(std::uint32_t iteration, const std::string& worker_id,
                       const ParticipantId& from, std::uint64_t params_hash, std::uint32_t begin,
                       std::uint32_t end, std::size_t count, std::int64_t now,
                       std::int64_t* round_trip_ns = nullptr);

  /// Past the deadline, a missing shard of a live worker is waited for
  /// until the worker usually answers (its round-trip average + 25 %; with
  /// none yet, what the planner takes for as many samples at
  /// `local_ns_per_sample`) if that is after `now` and before the planner
  /// could evaluate it itself; returns that time, or none: evaluate it now
  /// (also when it is done or not a pending shard).
  std::optional<std::int64_t> WaitUntil(int begin, double local_ns_per_sample,
                                        std::int64_t now) const;
  bool done(int begin) const;
  /// Ends a shard's wait: counted returned if done, else late, and then the
  /// planner's (costs arriving later are kTaken). Returns whether done.
  bool Close(int begin);
  /// The pending shards by begin: (end, worker, done).
  struct Shard {
    int end{0};
    std::string worker_id;
    bool done{false};
    bool local{false};
  };
  const std::map<int, Shard>& shards() const;
  /// The iteration is over: later costs are kOldIteration.
  void Finish() { pending_.reset(); }

 private:
  struct Worker {
    ParticipantId participant{};
    std::int64_t last_heard_ns{0};
    std::uint64_t params_hash{0};
    bool alive{false};
    double round_trip_ns{0.0};
    std::int64_t excluded_until_ns{0};
    WorkerRecord record;
    bool IsFrom(const ParticipantId& p) const {
      return participant == ParticipantId{} || p == ParticipantId{} || p == participant;
    }
  };
  struct Pending {
    std::uint32_t iteration{0};
    std::map<int, Shard> shards;
    int returned{0};
    std::int64_t sent_ns{0};
  };

  ShardCoordinatorParams params_;
  std::map<std::string, Worker> workers_;
  std::optional<Pending> pending_;
  int local_begin_{0};
};

}  // namespace sigmaplan::nodes
