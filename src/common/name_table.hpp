// Choices as types: each enum class has one table of names beside it, used for parsing,
// printing, the docs and the error that lists the allowed names (as Abseil's flag enums and
// Ceres's StringToLinearSolverType do). No raw string comparisons below the command line.
// [docs/STYLE.md 6b]
#pragma once

#include <array>
#include <cstddef>
#include <initializer_list>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace pmbc {

//! One name of a value of the enum class E.
template <class E>
struct NamedValue {
  E value{};
  std::string_view name;
};

//! The names of the values of an enum class E. Each value has one canonical name, which
//! parses and prints; an alias (an older spelling) parses but never prints:
//!   inline constexpr NameTable<EngineKind> kEngineNames{{{EngineKind::kThesis, "thesis"},
//!                                                        {EngineKind::kExact, "exact"},
//!                                                        {EngineKind::kIda, "ida"}}};
//! The constructor checks the table (no value or name twice, every alias of a value with a
//! canonical name), so a bad constexpr table does not compile.
template <class E>
class NameTable {
 public:
  using Entry = NamedValue<E>;
  //! Canonical names and aliases a table holds at most.
  static constexpr std::size_t kCapacity = 16;

  constexpr NameTable(std::initializer_list<Entry> names,
                      std::initializer_list<Entry> aliases = {}) {
    if (names.size() == 0) throw std::invalid_argument("NameTable: no names");
    if (names.size() + aliases.size() > kCapacity) {
      throw std::invalid_argument("NameTable: more names than kCapacity");
    }
    for (const Entry& e : names) {
      if (Lookup(e.name) || HasCanonical(e.value)) {
        throw std::invalid_argument("NameTable: a value or a name twice");
      }
      entries_[size_++] = e;
      names_ = size_;
    }
    for (const Entry& e : aliases) {
      if (Lookup(e.name) || !HasCanonical(e.value)) {
        throw std::invalid_argument("NameTable: an alias twice or of a value without a name");
      }
      entries_[size_++] = e;
    }
  }

  //! The canonical name of `value` ("?" for a value the table lacks).
  constexpr std::string_view Name(E value) const {
    for (const Entry& e : Entries()) {
      if (e.value == value) return e.name;
    }
    return "?";
  }

  //! The value named `text` (a canonical name or an alias); nullopt for any other text.
  constexpr std::optional<E> Find(std::string_view text) const {
    const Entry* e = Lookup(text);
    if (e == nullptr) return std::nullopt;
    return e->value;
  }

  //! The value named `text`; throws std::invalid_argument
  //! "unknown <what> '<text>'; choose <Choices()>" otherwise.
  E Parse(std::string_view text, std::string_view what) const {
    if (const Entry* e = Lookup(text)) return e->value;
    std::string message = "unknown ";
    message.append(what).append(" '").append(text).append("'; choose ").append(Choices());
    throw std::invalid_argument(message);
  }

  //! The canonical names in order, "a, b" + last_sep + "c" ("thesis, exact or ida").
  std::string Choices(std::string_view last_sep = " or ") const {
    std::string s;
    for (std::size_t i = 0; i < names_; ++i) {
      if (i > 0) s.append(i + 1 == names_ ? last_sep : std::string_view(", "));
      s.append(entries_[i].name);
    }
    return s;
  }

  //! The values with their canonical names, in the table's order (no aliases).
  constexpr std::span<const Entry> Entries() const { return {entries_.data(), names_}; }
  //! The aliases, in the table's order.
  constexpr std::span<const Entry> Aliases() const {
    return {entries_.data() + names_, size_ - names_};
  }
  //! The canonical names, in the table's order (for the docs and lists of allowed values).
  std::vector<std::string> Names() const {
    std::vector<std::string> names;
    for (const Entry& e : Entries()) names.emplace_back(e.name);
    return names;
  }

 private:
  constexpr const Entry* Lookup(std::string_view text) const {
    for (std::size_t i = 0; i < size_; ++i) {
      if (entries_[i].name == text) return &entries_[i];
    }
    return nullptr;
  }
  constexpr bool HasCanonical(E value) const {
    for (std::size_t i = 0; i < names_; ++i) {
      if (entries_[i].value == value) return true;
    }
    return false;
  }

  std::array<Entry, kCapacity> entries_{};
  std::size_t names_ = 0;  //!< entries_[0, names_) are the canonical names, then the aliases
  std::size_t size_ = 0;
};

}  // namespace pmbc
