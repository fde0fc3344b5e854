#pragma once
// The state that lives with the neighbor list's entries across steps: each entry's contact
// flag (when the scene counts collisions: a contact begun is a pair touching now that was
// not at the previous step) and the contact law's History (a matched contact's reach).
// A list build carries it to the new list; entries new to the list start without it.
//
// Only the old entries that hold state (the touching ones, under 1% at the paper's
// densities) need carrying: they are found in a scan of the old state, and each is looked
// up in the new list by a binary search of its row, once per build for every array.
// The History is saved to checkpoints as the columns the law declares (Law::fields).
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "shaker/contact/contact_law.hpp"
#include "shaker/dem/dem_state.hpp"
#include "shaker/dem/rank_transport.hpp"
#include "shaker/neighbor/neighbor_list.hpp"
#include "shaker/neighbor/once_within_tiles.hpp"
#include "shaker/util/parallel.hpp"

namespace shaker {

struct NoEntryArray {};

template <AnyContactLaw Law, bool with_flags>
class EntryState {
 public:
  using History = typename Law::History;
  static constexpr bool has_history = keeps_history<Law>;
  // Whether any state lives across steps, and so crosses list builds.
  static constexpr bool carries = with_flags || has_history;

  std::uint8_t* flags() {
    if constexpr (with_flags) return flags_.data();
    return nullptr;
  }
  History* history() {
    if constexpr (has_history) return history_.data();
    return nullptr;
  }
  const History* history() const {
    if constexpr (has_history) return history_.data();
    return nullptr;
  }

  // Before a build: the present list becomes the old one (its state stays readable).
  void set_aside(NeighborList& list) {
    if constexpr (carries) std::swap(old_list_, list);
  }

  // After a build: the state of the old list's entries that hold any, on the new list's
  // entries of the same pairs. `old_row_of` names the old entries' rows; `new_to_old` the
  // disks' old indices where the build reordered them (empty: not reordered).
  void carry_to(const NeighborList& list, const std::vector<std::uint32_t>& old_row_of,
                const std::vector<std::uint32_t>& new_to_old, const Law& law) {
    if constexpr (carries) {
      map_entries(list, old_row_of, new_to_old, law);
      if constexpr (with_flags) carry_over(flags_, old_flags_, std::uint8_t{0}, list);
      if constexpr (has_history) carry_over(history_, old_history_, History{}, list);
    }
  }

  // Where one system is divided over ranks (tile_ranks.hpp) and a reorder moves disks
  // from one rank's rows to another's: after set_aside, the old entries that hold state,
  // of every rank's rows, made one old list on every rank whose rows hold those entries
  // only (all that carry_to reads of it). `old_row_of` names the old entries' rows, and
  // is made that list's.
  void share_held(RankTransport& ranks, const Law& law, std::vector<std::uint32_t>& old_row_of) {
    if constexpr (carries) {
      static_assert(std::is_trivially_copyable_v<History>, "a contact's History travels between ranks as bytes");
      constexpr std::size_t history_bytes = has_history ? sizeof(History) : 0;
      constexpr std::size_t record = 2 * sizeof(std::uint32_t) + 1 + history_bytes;
      std::vector<std::byte> mine;
      for (std::uint32_t m = 0; m < old_list_.neighbors.size(); ++m) {
        if (!holds_state(m, law)) continue;
        const std::size_t at = mine.size();
        mine.resize(at + record);
        std::byte* out = mine.data() + at;
        std::memcpy(out, &old_row_of[m], sizeof(std::uint32_t));
        std::memcpy(out + 4, &old_list_.neighbors[m], sizeof(std::uint32_t));
        std::uint8_t flag = 0;
        if constexpr (with_flags) flag = flags_[m];
        std::memcpy(out + 8, &flag, 1);
        if constexpr (has_history) std::memcpy(out + 9, &history_[m], history_bytes);
      }
      const std::vector<std::byte> all = ranks.all_gather_bytes(mine);
      // Rank by rank, each in its rows' order: ascending rows, as a list's entries are.
      const std::size_t held = all.size() / record, rows = old_list_.rows();
      old_list_.neighbors.resize(held);
      old_row_of.resize(held);
      if constexpr (with_flags) flags_.resize(held);
      if constexpr (has_history) history_.resize(held);
      std::fill(old_list_.offsets.begin(), old_list_.offsets.end(), 0);
      for (std::size_t k = 0; k < held; ++k) {
        const std::byte* in = all.data() + k * record;
        std::memcpy(&old_row_of[k], in, sizeof(std::uint32_t));
        std::memcpy(&old_list_.neighbors[k], in + 4, sizeof(std::uint32_t));
        if constexpr (with_flags) std::memcpy(&flags_[k], in + 8, 1);
        if constexpr (has_history) std::memcpy(&history_[k], in + 9, history_bytes);
        ++old_list_.offsets[old_row_of[k] + 1];
      }
      for (std::size_t i = 0; i < rows; ++i) old_list_.offsets[i + 1] += old_list_.offsets[i];
    }
  }

  // The state as a checkpoint holds it, and back (refusing what the law would not have
  // written: missing columns, another law's, values it calls wrong).
  void save(DemState& s) const {
    if constexpr (with_flags) s.contact_flags = flags_;
    s.contact_history.clear();
    if constexpr (has_history)
      for (const HistoryField<Law>& field : Law::fields) {
        std::vector<double> column(history_.size());
        for (std::size_t m = 0; m < column.size(); ++m) column[m] = history_[m].*field.member;
        s.contact_history.push_back({field.name, std::move(column)});
      }
  }
  void load(DemState& s, std::size_t entries, const Law& law) {
    if constexpr (with_flags) {
      if (s.contact_flags.size() != entries) throw std::invalid_argument("saved engine state lacks contact flags");
      flags_ = std::move(s.contact_flags);
    }
    if constexpr (has_history) {
      history_.assign(entries, History{});
      for (const HistoryField<Law>& field : Law::fields) {
        const auto it = std::find_if(s.contact_history.begin(), s.contact_history.end(),
                                     [&](const auto& c) { return c.first == field.name; });
        if (it == s.contact_history.end())
          throw std::invalid_argument("saved engine state lacks " + std::string(field.name) +
                                      ", which the contact law " + std::string(Law::name) +
                                      " keeps (saved with another law)");
        if (it->second.size() != entries)
          throw std::invalid_argument("saved " + std::string(field.name) + " has " + std::to_string(it->second.size()) +
                                      " values for " + std::to_string(entries) + " list entries");
        for (std::size_t m = 0; m < entries; ++m) {
          const double v = it->second[m];
          if (const std::string why = field.problem(v, law); !why.empty()) {
            std::ostringstream message;
            message << "saved " << field.name << "[" << m << "] = " << v << " " << why;
            throw std::invalid_argument(message.str());
          }
          history_[m].*field.member = v;
        }
      }
    }
    for (const auto& [name, column] : s.contact_history)
      if (!declares(name))
        throw std::invalid_argument("saved engine state has " + name + ", which the contact law " +
                                    std::string(Law::name) + " does not keep (saved with another law)");
  }

  std::size_t bytes() const {
    auto b = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    std::size_t total = 0;
    if constexpr (carries) total += b(old_list_.offsets) + b(old_list_.neighbors) + b(carried_);
    if constexpr (with_flags) total += b(flags_) + b(old_flags_);
    if constexpr (has_history) total += b(history_) + b(old_history_);
    return total;
  }

 private:
  static bool declares(const std::string& name) {
    if constexpr (has_history)
      return std::any_of(Law::fields.begin(), Law::fields.end(), [&](const auto& f) { return name == f.name; });
    return false;
  }

  bool holds_state(std::uint32_t m, const Law& law) const {
    bool held = false;
    if constexpr (with_flags) held = flags_[m] != 0;
    if constexpr (has_history) held = held || law.in_contact(history_[m]);
    return held;
  }

  // carried_ = (entry of the new list, its entry in the old list) for the old entries
  // holding state.
  void map_entries(const NeighborList& list, const std::vector<std::uint32_t>& old_row_of,
                   const std::vector<std::uint32_t>& new_to_old, const Law& law) {
    carried_.clear();
    if (old_list_.rows() != list.rows()) return;  // the first build: nothing touches yet
    const std::size_t n = list.rows();
    std::vector<std::uint32_t> old_to_new;
    if (!new_to_old.empty()) {
      old_to_new.resize(n);
      for_each_block(n, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) old_to_new[new_to_old[i]] = static_cast<std::uint32_t>(i);
      });
    }
    auto new_index = [&](std::uint32_t old) { return old_to_new.empty() ? old : old_to_new[old]; };
    auto old_index = [&](std::uint32_t i) { return new_to_old.empty() ? i : new_to_old[i]; };
    // The row of pair (i, j) in a list: i's, unless the list holds a pair of one tile in its
    // lower disk's row only.
    auto row_of_pair = [](const NeighborList& l, std::uint32_t i, std::uint32_t j) {
      return l.once_within > 0 && j < i && in_one_tile(i, j, l.once_within) ? j : i;
    };
    const std::size_t entries = old_list_.neighbors.size(), grain = 16 * default_grain;
    std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> found((entries + grain - 1) / grain);
    for_each_block(
        entries,
        [&](std::size_t b, std::size_t e) {
          auto& out = found[b / grain];
          out.clear();
          auto carry = [&](std::uint32_t m) {
            const std::uint32_t oi = old_row_of[m], oj = old_list_.neighbors[m];
            const std::uint32_t i = new_index(oi), j = new_index(oj);
            // The new list holds the pair in one row or in both. Each of its entries takes
            // the state of the old list's entry in its own disk's row where the old list has
            // one, else of the one in the partner's: a pair held once in the old list and
            // twice in the new gives its state to both entries, and one held twice and now
            // once takes it from one of them.
            for (const auto& [row, partner] : {std::pair{i, j}, std::pair{j, i}}) {
              if (row_of_pair(list, row, partner) != row) continue;
              if (row_of_pair(old_list_, old_index(row), old_index(partner)) != oi) continue;
              const auto begin = list.neighbors.begin() + list.offsets[row];
              const auto end = list.neighbors.begin() + list.offsets[row + 1];
              const auto it = std::lower_bound(begin, end, partner);
              if (it != end && *it == partner)
                out.emplace_back(static_cast<std::uint32_t>(it - list.neighbors.begin()), m);
            }
          };
          std::size_t m = b;
          if constexpr (with_flags && !has_history) {
            // The flags alone, eight at a time: nearly all are 0.
            const std::uint8_t* flags = flags_.data();
            for (; m + 8 <= e; m += 8) {
              std::uint64_t word;
              std::memcpy(&word, flags + m, 8);
              if (word != 0)
                for (std::size_t k = m; k < m + 8; ++k)
                  if (flags[k]) carry(static_cast<std::uint32_t>(k));
            }
          }
          for (; m < e; ++m)
            if (holds_state(static_cast<std::uint32_t>(m), law)) carry(static_cast<std::uint32_t>(m));
        },
        grain);
    for (const auto& f : found) carried_.insert(carried_.end(), f.begin(), f.end());
  }

  template <class T>
  void carry_over(std::vector<T>& values, std::vector<T>& old_values, T absent, const NeighborList& list) {
    values.swap(old_values);
    values.resize(list.neighbors.size());
    for_each_block(values.size(),
                   [&](std::size_t b, std::size_t e) { std::fill(values.begin() + b, values.begin() + e, absent); });
    for (const auto& [to, from] : carried_) values[to] = old_values[from];
  }

  NeighborList old_list_;  // the previous list, while its state is carried over
  std::vector<std::pair<std::uint32_t, std::uint32_t>> carried_;
  [[no_unique_address]] std::conditional_t<with_flags, std::vector<std::uint8_t>, NoEntryArray> flags_, old_flags_;
  [[no_unique_address]] std::conditional_t<has_history, std::vector<History>, NoEntryArray> history_, old_history_;
};

}  // namespace shaker
