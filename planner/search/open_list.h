// Open lists: a min-queue ordered by two integer keys then insertion order (FIFO among equal
// keys, so ties never depend on addresses), and an alternation of several such queues with
// priority boosting of the preferred-operator queue, as in LAMA / Fast Downward.
#pragma once

#include <cstdint>
#include <queue>
#include <vector>

namespace pileplan::planner::search {

template <class T>
class TieBreakingQueue {
 public:
  void push(std::int64_t key1, std::int64_t key2, const T& value) {
    heap_.push(Item{key1, key2, next_++, value});
  }
  T pop() {
    T v = heap_.top().value;
    heap_.pop();
    return v;
  }
  bool empty() const { return heap_.empty(); }
  std::size_t size() const { return heap_.size(); }
  std::size_t memory_bytes() const { return heap_.size() * sizeof(Item) * 3 / 2; }

 private:
  struct Item {
    std::int64_t key1, key2;
    std::uint64_t seq;
    T value;
    // std::priority_queue is a max-heap: "less" means "popped later".
    bool operator<(const Item& o) const {
      if (key1 != o.key1) return key1 > o.key1;
      if (key2 != o.key2) return key2 > o.key2;
      return seq > o.seq;
    }
  };
  std::priority_queue<Item> heap_;
  std::uint64_t next_ = 0;
};

template <class T>
class AlternationQueue {
 public:
  explicit AlternationQueue(std::size_t n) : queues_(n), priority_(n, 0) {}

  void push(std::size_t queue, std::int64_t key1, std::int64_t key2, const T& value) {
    queues_[queue].push(key1, key2, value);
  }
  // Pops from the non-empty queue with the lowest priority counter (lowest index on ties) and
  // charges that queue one unit.
  T pop() {
    std::size_t best = queues_.size();
    for (std::size_t i = 0; i < queues_.size(); ++i)
      if (!queues_[i].empty() && (best == queues_.size() || priority_[i] < priority_[best]))
        best = i;
    ++priority_[best];
    return queues_[best].pop();
  }
  void boost(std::size_t queue, std::int64_t amount) { priority_[queue] -= amount; }
  bool empty() const {
    for (const auto& q : queues_)
      if (!q.empty()) return false;
    return true;
  }
  std::size_t size() const {
    std::size_t n = 0;
    for (const auto& q : queues_) n += q.size();
    return n;
  }
  std::size_t memory_bytes() const {
    std::size_t n = 0;
    for (const auto& q : queues_) n += q.memory_bytes();
    return n;
  }

 private:
  std::vector<TieBreakingQueue<T>> queues_;
  std::vector<std::int64_t> priority_;
};

}  // namespace pileplan::planner::search
