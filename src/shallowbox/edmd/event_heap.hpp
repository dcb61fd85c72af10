#pragma once
// Indexed d-ary min-heap over particles: one entry per particle, ordered by a key the
// caller owns (the particle's next event time) and passes in, so the heap holds no pointer
// into its owner (which may be moved).  After changing a particle's key, call
// update(i, keys).  O(log_d N) per update; top() is the particle with the earliest event.
//
// Arity by measurement (bench/edmd_gas_bench.cpp, docs/PERFORMANCE.md, "Event queue"):
// one entry per particle keeps the queue O(N); arities 2, 4 and 8 are within ~10 % of each
// other, 4 is as good as 8 at the scenes' sizes (<= 10^4) with half the binary depth.

#include <vector>

namespace shallowbox::edmd {

template <int Arity>
class BasicEventHeap {
  static_assert(Arity >= 2);

 public:
  // keys[i] is particle i's event time.
  void build(const std::vector<double>& keys) {
    const int n = static_cast<int>(keys.size());
    heap_.resize(n);
    pos_.resize(n);
    for (int i = 0; i < n; ++i) heap_[i] = pos_[i] = i;
    for (int p = n / Arity; p >= 0; --p) sift_down(p, keys.data());
  }
  bool empty() const { return heap_.empty(); }
  int top() const { return heap_[0]; }
  void update(int i, const std::vector<double>& keys) {
    const int p = pos_[i];
    if (p > 0 && keys[i] < keys[heap_[(p - 1) / Arity]]) sift_up(p, keys.data());
    else sift_down(p, keys.data());
  }

 private:
  void sift_up(int p, const double* key) {
    const int i = heap_[p];
    const double t = key[i];
    while (p > 0) {
      const int parent = (p - 1) / Arity;
      if (key[heap_[parent]] <= t) break;
      place(p, heap_[parent]);
      p = parent;
    }
    place(p, i);
  }
  void sift_down(int p, const double* key) {
    const int n = static_cast<int>(heap_.size());
    if (n == 0) return;
    const int i = heap_[p];
    const double t = key[i];
    while (true) {
      const int first = Arity * p + 1;
      if (first >= n) break;
      const int last = first + Arity < n ? first + Arity : n;
      int child = first;
      double best = key[heap_[first]];
      for (int c = first + 1; c < last; ++c)
        if (key[heap_[c]] < best) best = key[heap_[child = c]];
      if (best >= t) break;
      place(p, heap_[child]);
      p = child;
    }
    place(p, i);
  }
  void place(int p, int i) {
    heap_[p] = i;
    pos_[i] = p;
  }
  std::vector<int> heap_, pos_;
};

using EventHeap = BasicEventHeap<4>;

}  // namespace shallowbox::edmd
