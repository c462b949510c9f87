// The state registry: every state the search has seen, packed into fixed-size bit rows stored
// in large chunks (stable addresses, no per-state allocation), with an open-addressing hash set
// of state ids as the duplicate check. States are never removed.
#pragma once

#include <memory>
#include <vector>

#include "packed_state.h"

namespace pileplan::planner::search {

class StateRegistry {
 public:
  explicit StateRegistry(std::size_t num_facts);

  std::size_t num_words() const { return words_; }
  std::size_t size() const { return size_; }

  // The packed row of a registered state; valid for the registry's lifetime.
  const Word* lookup(StateId id) const {
    return chunks_[id >> kChunkBits].get() + (id & kChunkMask) * words_;
  }

  // Registers the packed state `s` (num_words() words) unless an equal one exists. Returns its
  // id and whether it was new.
  std::pair<StateId, bool> insert(const Word* s);

  // Bytes held by the rows and the hash table.
  std::size_t memory_bytes() const;

 private:
  static constexpr unsigned kChunkBits = 14;  // 16384 states per chunk
  static constexpr StateId kChunkMask = (StateId{1} << kChunkBits) - 1;

  std::uint64_t hash(const Word* s) const;
  bool equal(const Word* a, const Word* b) const;
  void grow_table();
  Word* append(const Word* s);

  std::size_t words_;
  std::size_t size_ = 0;
  std::vector<std::unique_ptr<Word[]>> chunks_;
  // Open addressing with linear probing; each slot holds a state id (kNoState: empty) and the
  // high bits of its hash to skip most row comparisons.
  struct Slot {
    StateId id = kNoState;
    std::uint32_t tag = 0;
  };
  std::vector<Slot> table_;
  std::size_t mask_ = 0;
};

}  // namespace pileplan::planner::search
