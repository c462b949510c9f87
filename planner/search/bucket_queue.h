// A monotone min-queue of (integer key, value) for Dijkstra-style explorations: keys below a
// bound live in buckets (O(1) push and pop, the common case of small action costs), larger
// keys in a binary heap. Keys popped never decrease, so buckets are scanned once per run.
#pragma once

#include <cstdint>
#include <queue>
#include <utility>
#include <vector>

namespace pileplan::planner::search {

template <class T>
class BucketQueue {
 public:
  void push(std::int64_t key, T value) {
    if (key < kMaxBucket) {
      const auto k = static_cast<std::size_t>(key);
      if (k >= buckets_.size()) buckets_.resize(k + 1);
      buckets_[k].push_back(value);
      ++in_buckets_;
    } else {
      heap_.emplace(key, value);
    }
  }
  bool empty() const { return in_buckets_ == 0 && heap_.empty(); }
  // Pops an entry with the smallest key. Precondition: !empty().
  std::pair<std::int64_t, T> pop() {
    if (in_buckets_ > 0) {
      // FIFO within a bucket: entries of equal key leave in the order they came.
      while (read_ == buckets_[current_].size()) {
        buckets_[current_].clear();
        ++current_;
        read_ = 0;
      }
      const T v = buckets_[current_][read_++];
      --in_buckets_;
      return {static_cast<std::int64_t>(current_), v};
    }
    const auto top = heap_.top();
    heap_.pop();
    return top;
  }
  void clear() {
    for (auto& b : buckets_) b.clear();
    in_buckets_ = 0;
    current_ = 0;
    read_ = 0;
    heap_ = {};
  }

 private:
  static constexpr std::int64_t kMaxBucket = 1 << 16;
  std::vector<std::vector<T>> buckets_;
  std::size_t current_ = 0;
  std::size_t read_ = 0;  // next entry of buckets_[current_]
  std::size_t in_buckets_ = 0;
  using Entry = std::pair<std::int64_t, T>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap_;
};

}  // namespace pileplan::planner::search
