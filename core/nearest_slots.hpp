#pragma once
// The people nobody tracks, one nearest point each, in a fixed number of slots (no heap: the
// control cycle and the perception task fill one every frame).
//
// Why one slot per person and not one point for all of them: a step that retreats from the
// nearest untracked person can close on a second one, and with a single point the second is not
// in the guard at all until he becomes the nearest (issue 14, suite run 43: three people).
//
// More people than slots: the N - 1 nearest keep a slot each and the last slot holds the
// nearest point of all the others together (the nearest of their union, which is what the single
// point was for everyone). Nobody is dropped from the separation: the governing distance is
// always in a slot.
#include <array>
#include <cstddef>

namespace aca {

// Depth candidates and person-sized pieces beside the tracked one, or on the skeleton sensor the
// second skeleton and the position-only players (the Kinect v1 SDK reports six players): the
// simulated cell holds at most four people, so four slots cover it without merging.
inline constexpr int kMaxUntrackedPeople = 4;

template <typename T, int N = kMaxUntrackedPeople>
class NearestSlots {
  static_assert(N >= 1);

 public:
  void clear() { count_ = 0; }
  // One person's nearest point, distance_m from the arm. While a slot is free it gets its own;
  // then it competes for the farthest slot, so the slots always hold the N nearest: the N - 1
  // nearest people and, in the last one, the nearest point of everyone else.
  void add(const T& item, double distance_m) {
    if (count_ < N) {
      put(count_++, item, distance_m);
      return;
    }
    int farthest = 0;
    for (int i = 1; i < N; ++i) {
      if (distance_[at(i)] > distance_[at(farthest)]) farthest = i;
    }
    if (distance_m < distance_[at(farthest)]) put(farthest, item, distance_m);
  }
  // Slot i is freed (the last slot's item takes its place).
  void erase(int i) {
    --count_;
    put(i, items_[at(count_)], distance_[at(count_)]);
  }
  int size() const { return count_; }
  bool empty() const { return count_ == 0; }
  static constexpr int capacity() { return N; }
  const T& operator[](int i) const { return items_[at(i)]; }
  T& operator[](int i) { return items_[at(i)]; }
  double distance_m(int i) const { return distance_[at(i)]; }
  // The slot of the nearest one (-1 when empty).
  int nearest() const {
    int best = -1;
    for (int i = 0; i < count_; ++i) {
      if (best < 0 || distance_[at(i)] < distance_[at(best)]) best = i;
    }
    return best;
  }
  const T* begin() const { return items_.data(); }
  const T* end() const { return items_.data() + count_; }

 private:
  static std::size_t at(int i) { return static_cast<std::size_t>(i); }
  void put(int i, const T& item, double distance_m) {
    items_[at(i)] = item;
    distance_[at(i)] = distance_m;
  }

  std::array<T, N> items_{};
  std::array<double, N> distance_{};
  int count_ = 0;
};

}  // namespace aca
