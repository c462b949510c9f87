#include "state_registry.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace pileplan::planner::search {

namespace {
std::uint64_t mix(std::uint64_t x) {
  // splitmix64 finaliser: cheap, deterministic, good avalanche.
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  x ^= x >> 31;
  return x;
}
}  // namespace

StateRegistry::StateRegistry(std::size_t num_facts)
    : words_(std::max<std::size_t>(1, words_for(num_facts))) {
  table_.resize(1024);
  mask_ = table_.size() - 1;
}

std::uint64_t StateRegistry::hash(const Word* s) const {
  std::uint64_t h = 0x9e3779b97f4a7c15ULL * (words_ + 1);
  for (std::size_t i = 0; i < words_; ++i) h = mix(h ^ s[i]) + i;
  return h;
}

bool StateRegistry::equal(const Word* a, const Word* b) const {
  return std::memcmp(a, b, words_ * sizeof(Word)) == 0;
}

Word* StateRegistry::append(const Word* s) {
  if (size_ >= kNoState - 1) throw std::length_error("state registry full");
  const std::size_t chunk = size_ >> kChunkBits;
  if (chunk == chunks_.size())
    chunks_.push_back(std::make_unique<Word[]>((std::size_t{1} << kChunkBits) * words_));
  Word* row = chunks_[chunk].get() + (size_ & kChunkMask) * words_;
  std::memcpy(row, s, words_ * sizeof(Word));
  ++size_;
  return row;
}

void StateRegistry::grow_table() {
  std::vector<Slot> bigger(table_.size() * 2);
  const std::size_t mask = bigger.size() - 1;
  for (const Slot& slot : table_) {
    if (slot.id == kNoState) continue;
    std::size_t i = hash(lookup(slot.id)) & mask;
    while (bigger[i].id != kNoState) i = (i + 1) & mask;
    bigger[i] = slot;
  }
  table_.swap(bigger);
  mask_ = mask;
}

std::pair<StateId, bool> StateRegistry::insert(const Word* s) {
  const std::uint64_t h = hash(s);
  const auto tag = static_cast<std::uint32_t>(h >> 32);
  std::size_t i = h & mask_;
  while (table_[i].id != kNoState) {
    if (table_[i].tag == tag && equal(lookup(table_[i].id), s)) return {table_[i].id, false};
    i = (i + 1) & mask_;
  }
  // Keep the load factor below 1/2 so that probes stay short.
  if ((size_ + 1) * 2 > table_.size()) {
    grow_table();
    i = h & mask_;
    while (table_[i].id != kNoState) i = (i + 1) & mask_;
  }
  const auto id = static_cast<StateId>(size_);
  append(s);
  table_[i] = Slot{id, tag};
  return {id, true};
}

std::size_t StateRegistry::memory_bytes() const {
  return chunks_.size() * (std::size_t{1} << kChunkBits) * words_ * sizeof(Word) +
         table_.capacity() * sizeof(Slot);
}

}  // namespace pileplan::planner::search
