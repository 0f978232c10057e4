#pragma once
// Which vessels the world waits for, and which are lost: the lock-step gate and the lost
// rule of docs/topics.md section 6, as plain bookkeeping (no DDS, time passed in) so that
// it is tested without processes.
//
// Each vessel is answered for by one command writer, its owner: the first writer that
// answers it. Commands of any other writer are refused while the owner is there. A vessel
// is lost when
//   - its owner went away (the writer was deleted or its process's participant left or
//     outlived its lease) and no other writer has written for it: "process gone";
//   - in real time, its owner's liveliness lease expired: "liveliness";
//   - it stayed silent longer than the silence timeout: "silent" (in lock-step counted
//     from the later of its last answer and the publication of the tick it owes).
// A writer's liveliness never decides anything in lock-step: the sim clock stands still
// while the world waits, so waiting costs no result and a false "lost" would change it.
// A lost vessel whose writer (the old owner, or any writer once the owner is gone)
// answers again is re-admitted; in lock-step, if the current tick was published after the
// loss (with the vessel lost, so the coordinator gave it no point), it owes answers from
// the next tick on.

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace usv::sim {

/// A command writer's identity (its DDS GUID).
using WriterKey = std::array<std::uint8_t, 16>;

enum class CommandVerdict {
  kAnswer,         ///< the owner's command for the current tick (real time: any tick): apply it
  kRepeat,         ///< the owner's command for a tick already passed: heard, nothing to apply
  kFuture,         ///< lock-step: a tick the world has not published: refused, counted
  kForeignWriter,  ///< another writer than the vessel's owner: refused, counted
  kUnknownVessel,  ///< not a vessel of the scenario: refused, counted
};
const char* toString(CommandVerdict verdict);

struct LostVessel {
  std::uint16_t id = 0;
  std::string reason;  ///< "process gone", "liveliness", "silent", "never joined"
};

class VesselLiveness {
 public:
  VesselLiveness(const std::vector<std::uint16_t>& vessel_ids, bool lock_step, double silence_timeout_s);

  /// Judges a command for `tick` by `writer`, received at now_s while the world's current
  /// (published) tick is current_tick.
  CommandVerdict onCommand(std::uint16_t vessel_id, std::uint64_t tick, const WriterKey& writer,
                           std::uint64_t current_tick, double now_s);
  /// The writer went away (unmatched).
  void onWriterGone(const WriterKey& writer);
  /// The writer's liveliness lease expired (counts in real time only).
  void onWriterLivelinessLost(const WriterKey& writer);
  /// A new tick was published: nobody can be silent about it before now.
  void onTickPublished(double now_s) { tick_published_s_ = now_s; }

  /// Newly lost vessels since the previous call (those owed by a gone or dead writer, and
  /// the silent ones). Collided vessels (markRetired) are never reported.
  std::vector<LostVessel> takeNewlyLost(double now_s, std::uint64_t current_tick);
  /// Vessels re-admitted since the previous call.
  std::vector<std::uint16_t> takeReadmitted();
  /// Marks a vessel lost from outside (e.g. it never joined at start-up).
  void markLost(std::uint16_t vessel_id);
  /// The vessel needs no answers any more and can be neither lost nor re-admitted.
  void markRetired(std::uint16_t vessel_id);

  /// True when every vessel that is not lost has answered `tick`.
  bool complete(std::uint64_t tick) const { return waitingFor(tick).empty(); }
  std::vector<std::uint16_t> waitingFor(std::uint64_t tick) const;
  bool isLost(std::uint16_t vessel_id) const;
  std::size_t liveCount() const;
  /// The owner of the vessel, if it has one.
  std::optional<WriterKey> owner(std::uint16_t vessel_id) const;

 private:
  struct Vessel {
    std::optional<WriterKey> owner;
    bool owner_gone = false;
    bool owner_dead = false;  // real time: liveliness lost
    std::optional<std::uint64_t> last_tick;
    double last_heard_s = 0.0;
    bool lost = false;
    bool retired = false;
    bool reported = false;           // its loss was handed out by takeNewlyLost
    std::uint64_t lost_at_tick = 0;  // the tick being waited for when it was lost
    std::uint64_t owes_from = 0;     // lock-step: the first tick it must answer (after a re-admission)
  };
  void readmit(std::uint16_t id, Vessel& v, std::uint64_t current_tick);

  bool lock_step_;
  double silence_timeout_s_;
  std::map<std::uint16_t, Vessel> vessels_;
  std::set<WriterKey> gone_writers_;
  std::vector<LostVessel> pending_lost_;
  std::vector<std::uint16_t> readmitted_;
  double tick_published_s_ = -1e300;
};

}  // namespace usv::sim
