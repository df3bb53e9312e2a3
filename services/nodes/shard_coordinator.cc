#include "services/nodes/shard_coordinator.h"

#include <algorithm>
#include <iterator>

#include "planner/rollout_worker.h"

namespace sigmaplan::nodes {

ShardCoordinator::StatusVerdict ShardCoordinator::OnStatus(const std::string& id,
                                                           const ParticipantId& from,
                                                           std::uint64_t params_hash,
                                                           std::int64_t now) {
  auto it = workers_.find(id);
  if (it == workers_.end()) {
    // A flood of made-up ids cannot grow the table (nor the status).
    if (workers_.size() >= kMaxWorkers) return StatusVerdict::kTableFull;
    it = workers_.emplace(id, Worker{}).first;
    it->second.record.id = id;
  }
  Worker& w = it->second;
  if (!w.IsFrom(from) && now - w.last_heard_ns <= params_.worker_timeout_ns) {
    return StatusVerdict::kIdInUse;
  }
  if (from != ParticipantId{}) w.participant = from;
  w.last_heard_ns = now;
  w.params_hash = params_hash;
  return StatusVerdict::kAccepted;
}

ParticipantId ShardCoordinator::OwnerOf(const std::string& id) const {
  const auto it = workers_.find(id);
  return it == workers_.end() ? ParticipantId{} : it->second.participant;
}

std::optional<std::uint64_t> ShardCoordinator::ParamsHashOf(const std::string& id) const {
  const auto it = workers_.find(id);
  if (it == workers_.end()) return std::nullopt;
  return it->second.params_hash;
}

std::vector<ShardCoordinator::Change> ShardCoordinator::Update(std::int64_t now) {
  for (auto it = workers_.begin(); it != workers_.end();) {
    const bool forgotten = !it->second.alive && now - it->second.last_heard_ns >
                                                    kForgetTimeouts * params_.worker_timeout_ns;
    it = forgotten ? workers_.erase(it) : std::next(it);
  }
  std::vector<Change> changes;
  for (auto& [id, w] : workers_) {
    const bool alive = now - w.last_heard_ns <= params_.worker_timeout_ns &&
                       w.params_hash == params_.params_hash;
    if (alive != w.alive) changes.push_back({id, alive});
    w.alive = alive;
    w.record.alive = alive;
  }
  return changes;
}

void ShardCoordinator::Exclude(const std::string& id, std::int64_t now) {
  const auto it = workers_.find(id);
  if (it != workers_.end()) it->second.excluded_until_ns = now + params_.worker_backoff_ns;
}

std::vector<WorkerRecord> ShardCoordinator::Workers() const {
  std::vector<WorkerRecord> records;
  for (const auto& [id, w] : workers_) records.push_back(w.record);
  return records;
}

std::vector<ShardAssignment> ShardCoordinator::Assign(std::uint32_t iteration, int samples,
                                                      std::int64_t now) {
  std::vector<std::string> live;
  for (const auto& [id, w] : workers_) {
    if (w.alive && now >= w.excluded_until_ns) live.push_back(id);
  }
  const int shares = static_cast<int>(live.size()) + (params_.evaluate_locally || live.empty());
  const int per = ChunkSize(samples, shares, params_.lanes);
  std::vector<ShardAssignment> assigned;
  Pending pending;
  pending.iteration = iteration;
  pending.sent_ns = now;
  int begin = 0;
  for (const std::string& id : live) {
    const int end = std::min(begin + per, samples);
    if (begin >= end) break;
    assigned.push_back({id, begin, end});
    pending.shards[begin] = {end, id, false, false};
    workers_[id].record.shards_assigned++;
    begin = end;
  }
  local_begin_ = begin;
  if (assigned.empty()) {
    pending_.reset();
  } else {
    pending_ = std::move(pending);
  }
  return assigned;
}

bool ShardCoordinator::all_returned() const {
  return !pending_ || pending_->returned == static_cast<int>(pending_->shards.size());
}

std::int64_t ShardCoordinator::deadline_ns() const {
  return pending_ ? pending_->sent_ns + params_.shard_deadline_ns : 0;
}

ShardCoordinator::CostsVerdict ShardCoordinator::OnCosts(
    std::uint32_t iteration, const std::string& worker_id, const ParticipantId& from,
    std::uint64_t params_hash, std::uint32_t begin, std::uint32_t end, std::size_t count,
    std::int64_t now, std::int64_t* round_trip_ns) {
  if (!pending_ || iteration != pending_->iteration) return CostsVerdict::kOldIteration;
  const auto w = workers_.find(worker_id);
  if (w != workers_.end() && !w->second.IsFrom(from)) return CostsVerdict::kOtherParticipant;
  const auto shard = pending_->shards.find(static_cast<int>(begin));
  if (params_hash != params_.params_hash || shard == pending_->shards.end() ||
      shard->second.end != static_cast<int>(end) || shard->second.worker_id != worker_id ||
      end < begin || count != end - begin) {
    return CostsVerdict::kMismatch;
  }
  if (shard->second.done || shard->second.local) return CostsVerdict::kTaken;
  const std::int64_t round_trip = now - pending_->sent_ns;
  if (round_trip_ns != nullptr) *round_trip_ns = round_trip;
  if (w != workers_.end()) {
    double& average = w->second.round_trip_ns;
    average = average > 0.0 ? (1.0 - kAverageWeight) * average + kAverageWeight * round_trip
                            : static_cast<double>(round_trip);
  }
  shard->second.done = true;
  ++pending_->returned;
  return CostsVerdict::kAccepted;
}

std::optional<std::int64_t> ShardCoordinator::WaitUntil(int begin, double local_ns_per_sample,
                                                        std::int64_t now) const {
  if (!pending_) return std::nullopt;
  const auto shard = pending_->shards.find(begin);
  if (shard == pending_->shards.end() || shard->second.done || shard->second.local) {
    return std::nullopt;
  }
  const auto worker = workers_.find(shard->second.worker_id);
  if (worker == workers_.end() || !worker->second.alive) return std::nullopt;
  const int n = shard->second.end - begin;
  const double round_trip = worker->second.round_trip_ns > 0.0 ? worker->second.round_trip_ns
                                                               : local_ns_per_sample * n;
  const auto expected = pending_->sent_ns + static_cast<std::int64_t>(1.25 * round_trip);
  const auto local_done = now + static_cast<std::int64_t>(local_ns_per_sample * n);
  if (expected > now && expected < local_done) return expected;
  return std::nullopt;
}

bool ShardCoordinator::done(int begin) const {
  if (!pending_) return false;
  const auto shard = pending_->shards.find(begin);
  return shard != pending_->shards.end() && shard->second.done;
}

bool ShardCoordinator::Close(int begin) {
  if (!pending_) return false;
  const auto shard = pending_->shards.find(begin);
  if (shard == pending_->shards.end()) return false;
  Shard& s = shard->second;
  const auto worker = workers_.find(s.worker_id);
  if (worker != workers_.end()) {
    (s.done ? worker->second.record.shards_returned : worker->second.record.shards_late)++;
  }
  if (!s.done) s.local = true;
  return s.done;
}

const std::map<int, ShardCoordinator::Shard>& ShardCoordinator::shards() const {
  static const std::map<int, Shard> kNone;
  return pending_ ? pending_->shards : kNone;
}

}  // namespace sigmaplan::nodes
