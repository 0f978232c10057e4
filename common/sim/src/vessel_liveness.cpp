#include "usv/sim/vessel_liveness.hpp"

#include <algorithm>

namespace usv::sim {

const char* toString(CommandVerdict verdict) {
  switch (verdict) {
    case CommandVerdict::kAnswer: return "answer";
    case CommandVerdict::kRepeat: return "repeat";
    case CommandVerdict::kFuture: return "future tick";
    case CommandVerdict::kForeignWriter: return "foreign writer";
    case CommandVerdict::kUnknownVessel: return "unknown vessel";
  }
  return "?";
}

VesselLiveness::VesselLiveness(const std::vector<std::uint16_t>& vessel_ids, bool lock_step, double silence_timeout_s)
    : lock_step_(lock_step), silence_timeout_s_(silence_timeout_s) {
  for (std::uint16_t id : vessel_ids) vessels_[id];
}

void VesselLiveness::readmit(std::uint16_t id, Vessel& v, std::uint64_t current_tick) {
  if (!v.lost || v.retired) return;
  v.lost = false;
  v.reported = false;
  // A tick published after the loss went out with the vessel lost: the coordinator gave it
  // no point, so its agent cannot answer that tick. It owes answers from the next one.
  if (current_tick > v.lost_at_tick) v.owes_from = current_tick + 1;
  readmitted_.push_back(id);
}

CommandVerdict VesselLiveness::onCommand(std::uint16_t vessel_id, std::uint64_t tick, const WriterKey& writer,
                                         std::uint64_t current_tick, double now_s) {
  const auto found = vessels_.find(vessel_id);
  if (found == vessels_.end()) return CommandVerdict::kUnknownVessel;
  Vessel& v = found->second;
  if (gone_writers_.count(writer) != 0) return CommandVerdict::kForeignWriter;  // a late sample of a gone writer
  if (lock_step_ && tick > current_tick) return CommandVerdict::kFuture;
  if (!v.owner || v.owner_gone) {
    v.owner = writer;
    v.owner_gone = false;
    v.owner_dead = false;
  } else if (*v.owner != writer) {
    return CommandVerdict::kForeignWriter;
  }
  v.owner_dead = false;
  v.last_heard_s = now_s;
  readmit(vessel_id, v, current_tick);
  if (!lock_step_) return CommandVerdict::kAnswer;
  if (tick < current_tick || (v.last_tick && *v.last_tick >= tick)) return CommandVerdict::kRepeat;
  v.last_tick = tick;
  return CommandVerdict::kAnswer;
}

void VesselLiveness::onWriterGone(const WriterKey& writer) {
  gone_writers_.insert(writer);
  for (auto& [id, v] : vessels_) {
    if (v.owner && *v.owner == writer) v.owner_gone = true;
  }
}

void VesselLiveness::onWriterLivelinessLost(const WriterKey& writer) {
  if (lock_step_) return;
  for (auto& [id, v] : vessels_) {
    if (v.owner && *v.owner == writer) v.owner_dead = true;
  }
}

std::vector<LostVessel> VesselLiveness::takeNewlyLost(double now_s, std::uint64_t current_tick) {
  for (auto& [id, v] : vessels_) {
    if (v.lost || v.retired) continue;
    std::string reason;
    if (v.owner_gone) {
      reason = "process gone";
    } else if (!lock_step_ && v.owner_dead) {
      reason = "liveliness";
    } else {
      // A vessel nobody has answered for yet is judged at start-up ("never joined").
      const bool owes =
          v.owner && (!lock_step_ || ((!v.last_tick || *v.last_tick < current_tick) && current_tick >= v.owes_from));
      const double since = lock_step_ ? std::max(v.last_heard_s, tick_published_s_) : v.last_heard_s;
      if (owes && now_s - since > silence_timeout_s_) reason = "silent";
    }
    if (reason.empty()) continue;
    v.lost = true;
    v.lost_at_tick = current_tick;
    v.reported = true;
    pending_lost_.push_back({id, reason});
  }
  std::vector<LostVessel> lost;
  lost.swap(pending_lost_);
  return lost;
}

std::vector<std::uint16_t> VesselLiveness::takeReadmitted() {
  std::vector<std::uint16_t> readmitted;
  readmitted.swap(readmitted_);
  return readmitted;
}

void VesselLiveness::markLost(std::uint16_t vessel_id) {
  const auto found = vessels_.find(vessel_id);
  if (found == vessels_.end() || found->second.retired) return;
  found->second.lost = true;
  found->second.reported = true;
}

void VesselLiveness::markRetired(std::uint16_t vessel_id) {
  const auto found = vessels_.find(vessel_id);
  if (found != vessels_.end()) found->second.retired = true;
}

std::vector<std::uint16_t> VesselLiveness::waitingFor(std::uint64_t tick) const {
  std::vector<std::uint16_t> waiting;
  for (const auto& [id, v] : vessels_) {
    if (!v.lost && !v.retired && tick >= v.owes_from && (!v.last_tick || *v.last_tick < tick)) waiting.push_back(id);
  }
  return waiting;
}

bool VesselLiveness::isLost(std::uint16_t vessel_id) const {
  const auto found = vessels_.find(vessel_id);
  return found != vessels_.end() && found->second.lost;
}

std::size_t VesselLiveness::liveCount() const {
  return static_cast<std::size_t>(std::count_if(
      vessels_.begin(), vessels_.end(), [](const auto& entry) { return !entry.second.lost && !entry.second.retired; }));
}

std::optional<WriterKey> VesselLiveness::owner(std::uint16_t vessel_id) const {
  const auto found = vessels_.find(vessel_id);
  if (found == vessels_.end()) return std::nullopt;
  return found->second.owner;
}

}  // namespace usv::sim
