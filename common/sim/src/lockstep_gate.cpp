#include "usv/sim/lockstep_gate.hpp"

#include <algorithm>

namespace usv::sim {

LockStepGate::LockStepGate(const std::vector<std::uint16_t>& vessel_ids, double now_s) {
  for (std::uint16_t id : vessel_ids) peers_[id].last_heard_s = now_s;
}

bool LockStepGate::recordAnswer(std::uint16_t vessel_id, std::uint64_t tick, double now_s) {
  auto it = peers_.find(vessel_id);
  if (it == peers_.end()) return false;
  Peer& peer = it->second;
  if (!peer.last_tick || tick > *peer.last_tick) peer.last_tick = tick;
  peer.last_heard_s = now_s;
  return true;
}

void LockStepGate::markLost(std::uint16_t vessel_id) {
  auto it = peers_.find(vessel_id);
  if (it != peers_.end()) it->second.lost = true;
}

bool LockStepGate::isLost(std::uint16_t vessel_id) const {
  auto it = peers_.find(vessel_id);
  return it != peers_.end() && it->second.lost;
}

bool LockStepGate::complete(std::uint64_t tick) const { return waitingFor(tick).empty(); }

std::vector<std::uint16_t> LockStepGate::waitingFor(std::uint64_t tick) const {
  std::vector<std::uint16_t> waiting;
  for (const auto& [id, peer] : peers_) {
    if (!peer.lost && (!peer.last_tick || *peer.last_tick < tick)) waiting.push_back(id);
  }
  return waiting;
}

std::vector<std::uint16_t> LockStepGate::silentFor(double timeout_s, double now_s) const {
  std::vector<std::uint16_t> silent;
  for (const auto& [id, peer] : peers_) {
    if (!peer.lost && now_s - std::max(peer.last_heard_s, tick_published_s_) > timeout_s) silent.push_back(id);
  }
  return silent;
}

std::size_t LockStepGate::liveCount() const {
  std::size_t n = 0;
  for (const auto& entry : peers_) n += entry.second.lost ? 0 : 1;
  return n;
}

}  // namespace usv::sim
