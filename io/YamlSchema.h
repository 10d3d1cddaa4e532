#pragma once
// Typed, range-checked reading of a YamlTree with the error format of the campaign schema:
//   FILE:LINE:COL: key.path: what is wrong; accepted: ...[; did you mean 'x'?]
// thrown as sgf::Error(BadInput). A MapReader refuses duplicate and unknown keys as soon as it is
// made, so the first error a user sees is the first wrong key of the section, whatever its value.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "YamlTree.h"

namespace sgf::yaml {

/// A closed, open or half-open interval for numbers, printed in messages as "a number in (0, 1] kPa".
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool loOpen = false;
  bool hiOpen = false;
  std::string unit;

  static Range closed(double lo, double hi, std::string unit = "") { return {lo, hi, false, false, std::move(unit)}; }
  static Range positive(double hi = std::numeric_limits<double>::infinity(), std::string unit = "") {
    return {0, hi, true, false, std::move(unit)};
  }
  bool contains(double x) const;
  std::string text() const;  // "a number in (0, 1] kPa", "a number > 0", ...
};

/// Shortest round-trip text of a number ("0.05", "1e+13").
std::string formatNumber(double x);

/// The candidate nearest to `word` by edit distance (case-insensitive, a swap counts once), or
/// nothing when none is plausibly a typo of it. A candidate that extends `word` by a unit suffix
/// ("sigma0" → "sigma0_kPa") always counts.
std::optional<std::string> nearest(const std::string& word, const std::vector<std::string>& candidates);

/// "a, b or c".
std::string joinChoices(const std::vector<std::string>& words, const std::string& last = " or ");

[[noreturn]] void fail(const Document& doc, const Mark& mark, const std::string& keyPath, const std::string& what,
                       const std::string& accepted, const std::string& hint = "");

/// Readers of single nodes, for list items; `path` is the item's key path ("test.csa_percent[1]").
double readNumber(const Document& doc, const Node& node, const std::string& path, const Range& range);
std::int64_t readInteger(const Document& doc, const Node& node, const std::string& path, std::int64_t lo,
                         std::int64_t hi, const std::string& unit = "");

/// Where to look for a key that is unknown in one section but known in another, for suggestions.
using KeyIndex = std::vector<std::pair<std::string, std::vector<std::string>>>;  // section -> keys

/// "schema" and every "section.key" of a schema (io/campaign-reference.md's table lists exactly these).
std::vector<std::string> keyPaths(const KeyIndex& schema);

class MapReader {
 public:
  /// `node` null or absent reads as an empty map (every key at its default). `where` is the mark used
  /// when the section itself is missing. `index`, when given, lets an unknown key be found elsewhere.
  MapReader(const Document& doc, const Node* node, std::string path, std::vector<std::string> allowed, Mark where = {},
            const KeyIndex* index = nullptr);

  const Document& document() const { return *doc_; }
  const std::string& path() const { return path_; }
  std::string keyPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  bool has(const std::string& key) const { return find(key) != nullptr; }
  const Node* value(const std::string& key) const;  // nullptr when absent
  Mark keyMark(const std::string& key) const;       // the key's own position (the section's when absent)
  Mark mark() const { return mark_; }

  double number(const std::string& key, double fallback, const Range& range) const;
  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t lo, std::int64_t hi,
                       const std::string& unit = "") const;
  std::uint64_t unsignedInteger(const std::string& key, std::uint64_t fallback) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string string(const std::string& key, const std::string& fallback) const;
  /// One of `choices` (the YAML spellings), returned as its index; `fallback` is an index too.
  std::size_t choice(const std::string& key, std::size_t fallback, const std::vector<std::string>& choices) const;
  /// A present, non-empty list (its items are read by the caller), at most `maxItems` long.
  const Node* list(const std::string& key, std::size_t maxItems, const std::string& accepted) const;

  MapReader section(const std::string& key, std::vector<std::string> allowed) const;

  [[noreturn]] void failAt(const std::string& key, const std::string& what, const std::string& accepted,
                           const std::string& hint = "") const;

 private:
  const Entry* find(const std::string& key) const;
  const Node* present(const std::string& key) const { return value(key); }

  const Document* doc_;
  const Node* node_;
  std::string path_;
  Mark mark_;
  const KeyIndex* index_;
};

}  // namespace sgf::yaml
