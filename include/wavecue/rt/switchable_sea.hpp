#pragma once
// A sea the operator can change while the controller runs (`wavecue ctl set sea.hs_m=2`).
// The console thread builds the new sea (allocation, not RT) into a free slot and sends the
// slot number to the physics thread through the environment ring; the physics thread makes
// it current between two steps (adopt()), so a step never sees two seas. Slots are never
// reused or freed during a run (the RT thread frees nothing); after kSlots changes further
// changes are refused with a clear message.

#include <array>
#include <atomic>
#include <memory>

#include "wavecue/physics/sea.hpp"

namespace wavecue::rt {

class SwitchableSea final : public physics::Sea {
 public:
  static constexpr int kSlots = 32;
  explicit SwitchableSea(std::shared_ptr<const physics::Sea> initial) {
    slots_[0] = std::move(initial);
    used_ = 1;
    if (slots_[0]) {
      wind_W_ = slots_[0]->wind_W();
      current_W_ = slots_[0]->current_W();
    }
  }
  /// Console thread: stores a sea, returns its slot, or -1 when all slots are used.
  int prepare(std::shared_ptr<const physics::Sea> s) {
    const int n = used_.load(std::memory_order_relaxed);
    if (n >= kSlots || !s) return -1;
    slots_[static_cast<std::size_t>(n)] = std::move(s);
    used_.store(n + 1, std::memory_order_release);
    return n;
  }
  /// Physics thread, between steps.
  bool adopt(int slot) noexcept {
    if (slot < 0 || slot >= used_.load(std::memory_order_acquire)) return false;
    current_ = slot;
    generation_.store(generation_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
    return true;
  }
  void evaluate(const physics::SeaPoints& p, time_ns t,
                const physics::SeaSamples& out) const noexcept override {
    slots_[static_cast<std::size_t>(current_)]->evaluate(p, t, out);
  }
  std::span<const physics::WaveComponent> components() const noexcept override {
    return slots_[static_cast<std::size_t>(current_)]->components();
  }
  std::string_view kind() const noexcept override {
    return slots_[static_cast<std::size_t>(current_)]->kind();
  }
  /// +1 per adopted change (published in shm so the image generator re-reads the waves).
  std::uint64_t generation() const noexcept { return generation_.load(std::memory_order_acquire); }
  /// Components of the CURRENT sea, for the publisher thread: only valid to read right after
  /// a generation change was seen, copied out by the physics thread (see PhysicsOut).
  int current_slot() const noexcept { return current_; }
  const physics::Sea& slot(int i) const noexcept { return *slots_[static_cast<std::size_t>(i)]; }

 private:
  std::array<std::shared_ptr<const physics::Sea>, kSlots> slots_{};
  std::atomic<int> used_{0};
  int current_ = 0;  // physics thread only
  std::atomic<std::uint64_t> generation_{1};
};

}  // namespace wavecue::rt
