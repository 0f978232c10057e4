#include "usv/node/world_view.hpp"

#include "usv/node/shutdown.hpp"

namespace usv::node {

WorldView::WorldView(dds::Participant& participant, std::size_t fleet_size)
    : vessel_states_(participant, fleet_size),
      target_states_(participant, fleet_size),
      run_statuses_(participant, fleet_size) {}

void WorldView::poll() {
  for (msg::VesselState& s : vessel_states_.takeAll()) {
    auto it = vessels_.find(s.vessel_id());
    if (it == vessels_.end()) {
      vessels_.emplace(s.vessel_id(), std::move(s));
    } else if (s.tick() >= it->second.tick()) {
      it->second = std::move(s);
    }
  }
  for (msg::TargetState& s : target_states_.takeAll()) {
    if (!target_ || s.tick() >= target_->tick()) target_ = std::move(s);
  }
  for (msg::RunStatus& s : run_statuses_.takeAll()) {
    if (!run_status_ || s.tick() >= run_status_->tick() || s.finished()) run_status_ = std::move(s);
  }
}

bool WorldView::completeFor(std::uint64_t tick, const std::vector<std::uint16_t>& vessel_ids) const {
  if (!target_ || target_->tick() < tick) return false;
  for (std::uint16_t id : vessel_ids) {
    const msg::VesselState* s = vessel(id);
    if (s == nullptr || s->tick() < tick) return false;
  }
  return true;
}

bool WorldView::waitForTick(std::uint64_t tick, const std::vector<std::uint16_t>& vessel_ids,
                            std::chrono::milliseconds timeout, const std::function<void()>& keep_alive) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + timeout;
  auto next_keep_alive = Clock::now() + std::chrono::milliseconds(100);
  for (;;) {
    poll();
    if (completeFor(tick, vessel_ids)) return true;
    if (finished() || stopRequested() || Clock::now() >= deadline) return false;
    if (keep_alive && Clock::now() >= next_keep_alive) {
      keep_alive();
      next_keep_alive = Clock::now() + std::chrono::milliseconds(100);
    }
    // The world writes the target state after the vessel states, so it is the one to wait on.
    target_states_.waitForData(std::chrono::milliseconds(2));
  }
}

bool WorldView::waitForNews(std::chrono::milliseconds timeout) {
  const bool news = target_states_.waitForData(timeout);
  poll();
  return news;
}

const msg::VesselState* WorldView::vessel(std::uint16_t id) const {
  const auto it = vessels_.find(id);
  return it == vessels_.end() ? nullptr : &it->second;
}

}  // namespace usv::node
