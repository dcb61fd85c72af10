#pragma once
// Indexed d-ary min-heap over particles: one entry per particle, ordered by its next event
// time.  The caller owns the times (keys[i] for particle i) and, after changing one, calls
// update(i, keys); the heap keeps a copy of each key next to the particle's index in its
// nodes, so that a sift reads one contiguous run of Arity nodes per level (for Arity 4,
// one cache line) instead of Arity scattered keys: the difference between a heap that
// stays in cache and one that does not at 10^5 particles.  O(log_d N) per update; top()
// is the particle with the earliest event.
//
// Arity by measurement (bench/edmd_gas_bench.cpp, docs/PERFORMANCE.md, "Event queue"):
// one entry per particle keeps the queue O(N).  With the keys in the nodes, arities 4 and
// 8 are equal up to 10^4 particles and 8 is 15-25 % faster at 10^5 (half the levels, two
// cache lines each); the gas engine uses 8, the shallow box (<= 10^4 grains in its scenes)
// the default 4.

#include <cstdint>
#include <vector>

namespace shallowbox::edmd {

template <int Arity>
class BasicEventHeap {
  static_assert(Arity >= 2);

 public:
  struct Node {
    double key;
    std::int32_t particle;
  };
  // keys[i] is particle i's event time.
  void build(const std::vector<double>& keys) {
    const int n = static_cast<int>(keys.size());
    node_.resize(n);
    pos_.resize(n);
    for (int i = 0; i < n; ++i) node_[i] = {keys[i], i}, pos_[i] = i;
    for (int p = n / Arity; p >= 0; --p) sift_down(p);
  }
  bool empty() const { return node_.empty(); }
  int top() const { return node_[0].particle; }
  void update(int i, const std::vector<double>& keys) {
    const int p = pos_[i];
    node_[p].key = keys[i];
    if (p > 0 && keys[i] < node_[(p - 1) / Arity].key) sift_up(p);
    else sift_down(p);
  }
  // Every key shifted by the same amount (the caller shifts its own the same way, so the
  // copies stay bitwise equal).  Rounding is monotone: the heap order stands.
  void shift_keys(double delta) {
    for (Node& n : node_) n.key += delta;
  }

  // The nodes in heap order, and a heap made again from them (checkpoints): the same
  // order, so the same ties broken the same way.  restore returns false if `nodes` is not
  // a permutation of 0..n-1 in heap order with keys equal to `keys`.
  const std::vector<Node>& nodes() const { return node_; }
  bool restore(const std::vector<Node>& nodes, const std::vector<double>& keys) {
    const int n = static_cast<int>(nodes.size());
    if (keys.size() != nodes.size()) return false;
    std::vector<int> pos(nodes.size(), -1);
    for (int p = 0; p < n; ++p) {
      const int i = nodes[p].particle;
      if (i < 0 || i >= n || pos[i] >= 0 || !(nodes[p].key == keys[i])) return false;
      if (p > 0 && nodes[(p - 1) / Arity].key > nodes[p].key) return false;
      pos[i] = p;
    }
    node_ = nodes;
    pos_ = std::move(pos);
    return true;
  }

 private:
  void sift_up(int p) {
    const Node moving = node_[p];
    while (p > 0) {
      const int parent = (p - 1) / Arity;
      if (node_[parent].key <= moving.key) break;
      place(p, node_[parent]);
      p = parent;
    }
    place(p, moving);
  }
  void sift_down(int p) {
    const int n = static_cast<int>(node_.size());
    if (n == 0) return;
    const Node moving = node_[p];
    while (true) {
      const int first = Arity * p + 1;
      if (first >= n) break;
      const int last = first + Arity < n ? first + Arity : n;
      int child = first;
      double best = node_[first].key;
      for (int c = first + 1; c < last; ++c)
        if (node_[c].key < best) best = node_[child = c].key;
      if (best >= moving.key) break;
      place(p, node_[child]);
      p = child;
    }
    place(p, moving);
  }
  void place(int p, const Node& n) {
    node_[p] = n;
    pos_[n.particle] = p;
  }
  std::vector<Node> node_;
  std::vector<int> pos_;
};

using EventHeap = BasicEventHeap<4>;

}  // namespace shallowbox::edmd
