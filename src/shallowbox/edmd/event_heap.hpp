#pragma once
// Indexed binary min-heap over particles: one entry per particle, ordered by a key the
// caller owns (the particle's next event time) and passes in, so the heap holds no pointer
// into its owner (which may be moved).  After changing a particle's key, call
// update(i, keys).  O(log N) per update; top() is the particle with the earliest event.

#include <vector>

namespace shallowbox::edmd {

class EventHeap {
 public:
  // keys[i] is particle i's event time.
  void build(const std::vector<double>& keys) {
    keys_ = &keys;
    const int n = static_cast<int>(keys.size());
    heap_.resize(n);
    pos_.resize(n);
    for (int i = 0; i < n; ++i) heap_[i] = pos_[i] = i;
    for (int p = n / 2; p >= 0; --p) sift_down(p);
    keys_ = nullptr;
  }
  bool empty() const { return heap_.empty(); }
  int top() const { return heap_[0]; }
  void update(int i, const std::vector<double>& keys) {
    keys_ = &keys;
    sift_up(pos_[i]);
    sift_down(pos_[i]);
    keys_ = nullptr;
  }

 private:
  double key(int i) const { return (*keys_)[i]; }
  void sift_up(int p) {
    const int i = heap_[p];
    const double t = key(i);
    while (p > 0) {
      const int parent = (p - 1) / 2;
      if (key(heap_[parent]) <= t) break;
      place(p, heap_[parent]);
      p = parent;
    }
    place(p, i);
  }
  void sift_down(int p) {
    const int n = static_cast<int>(heap_.size());
    if (n == 0) return;
    const int i = heap_[p];
    const double t = key(i);
    while (true) {
      int child = 2 * p + 1;
      if (child >= n) break;
      if (child + 1 < n && key(heap_[child + 1]) < key(heap_[child])) ++child;
      if (key(heap_[child]) >= t) break;
      place(p, heap_[child]);
      p = child;
    }
    place(p, i);
  }
  void place(int p, int i) {
    heap_[p] = i;
    pos_[i] = p;
  }
  const std::vector<double>* keys_ = nullptr;  // only during build/update
  std::vector<int> heap_, pos_;
};

}  // namespace shallowbox::edmd
