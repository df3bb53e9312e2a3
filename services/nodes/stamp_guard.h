// The stamps of one source, judged against the receiver's clock: a stamp too
// far in the future is refused and never becomes the "last stamp" (one
// sample stamped in 2038 would otherwise make every later one look old), and
// a stamp not after the last accepted one is refused until it has happened
// `resync_after` times in a row: then the source's clock is taken to have
// jumped back (a restarted simulator, a corrected clock) and its stamps are
// followed from there. DDS-free: the nodes feed it.
#pragma once

#include <cstdint>
#include <string>

namespace sigmaplan::nodes {

class StampGuard {
 public:
  enum class Verdict {
    kAccept,             ///< after the last accepted stamp, not too far ahead
    kAcceptAfterResync,  ///< accepted as the start of a new clock (state kept on the old one is
                         ///< stale)
    kInFuture,           ///< more than max_future_ns after the receiver's clock
    kNotIncreasing,      ///< not after the last accepted stamp
  };

  /// max_future_ns >= 0; resync_after >= 1 (refusals in a row).
  StampGuard(std::int64_t max_future_ns, int resync_after)
      : max_future_ns_(max_future_ns), resync_after_(resync_after) {}

  /// Judges `stamp_ns` received at the receiver's `now_ns` (same clock as
  /// the stamps: the system clock); an accepted stamp becomes the last.
  Verdict Check(std::int64_t stamp_ns, std::int64_t now_ns) {
    if (stamp_ns > now_ns && stamp_ns - now_ns > max_future_ns_) return Verdict::kInFuture;
    if (has_last_ && stamp_ns <= last_ns_) {
      if (++refused_in_a_row_ < resync_after_) return Verdict::kNotIncreasing;
      Take(stamp_ns);
      return Verdict::kAcceptAfterResync;
    }
    Take(stamp_ns);
    return Verdict::kAccept;
  }

  /// Why `stamp_ns` got a refusing verdict, for the log: "stamp S ns is ...".
  std::string Why(Verdict verdict, std::int64_t stamp_ns) const {
    const std::string stamp = "stamp " + std::to_string(stamp_ns) + " ns";
    return verdict == Verdict::kInFuture
               ? stamp + " is more than " + std::to_string(max_future_ns_ / 1'000'000) +
                     " ms ahead of this host's clock"
               : stamp + " is not after the last accepted stamp " + std::to_string(last_ns_);
  }

  std::int64_t last_ns() const { return last_ns_; }

 private:
  void Take(std::int64_t stamp_ns) {
    last_ns_ = stamp_ns;
    has_last_ = true;
    refused_in_a_row_ = 0;
  }

  std::int64_t max_future_ns_;
  int resync_after_;
  std::int64_t last_ns_{0};
  bool has_last_{false};
  int refused_in_a_row_{0};
};

}  // namespace sigmaplan::nodes
