#include "YamlSchema.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <system_error>

#include "Error.h"
#include "NumberText.h"

namespace sgf::yaml {

namespace {

enum class Parsed { Ok, NotNumber, NonFinite };

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// YAML 1.2 core-schema numbers only: [-+]? (.d+ | d+(.d*)?) ([eE][-+]?d+)?, plus the YAML and C
// spellings of infinity and NaN, which are recognised so that they can be refused by name.
Parsed parseNumber(const std::string& s, double& out) {
  const std::string l = lower(s);
  for (const char* bad :
       {".inf", "+.inf", "-.inf", ".nan", "inf", "+inf", "-inf", "nan", "infinity", "+infinity", "-infinity"})
    if (l == bad) return Parsed::NonFinite;
  std::size_t i = 0;
  const std::size_t n = s.size();
  auto digits = [&] {
    const std::size_t start = i;
    while (i < n && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
    return i - start;
  };
  if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t mantissa = digits();
  if (i < n && s[i] == '.') {
    ++i;
    mantissa += digits();
  }
  if (mantissa == 0) return Parsed::NotNumber;
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
    if (digits() == 0) return Parsed::NotNumber;
  }
  if (i != n) return Parsed::NotNumber;
  // strtod accepts every string of this grammar; it reports overflow as ±HUGE_VAL.
  out = std::strtod(s.c_str(), nullptr);
  return std::isfinite(out) ? Parsed::Ok : Parsed::NonFinite;
}

// Optimal string alignment distance: Levenshtein plus adjacent transpositions.
std::size_t editDistance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

std::string numberWhat(const Node& node, const char* expected) { return "is " + describe(node) + ", not " + expected; }

}  // namespace

bool Range::contains(double x) const {
  if (loOpen ? !(x > lo) : !(x >= lo)) return false;
  if (hiOpen ? !(x < hi) : !(x <= hi)) return false;
  return true;
}

std::string Range::text() const {
  const bool hasLo = std::isfinite(lo), hasHi = std::isfinite(hi);
  std::string s = "a number";
  if (hasLo && hasHi)
    s += std::string(" in ") + (loOpen ? "(" : "[") + formatNumber(lo) + ", " + formatNumber(hi) + (hiOpen ? ")" : "]");
  else if (hasLo)
    s += (loOpen ? " > " : " >= ") + formatNumber(lo);
  else if (hasHi)
    s += (hiOpen ? " < " : " <= ") + formatNumber(hi);
  if (!unit.empty()) s += " " + unit;
  return s;
}

std::string formatNumber(double x) {
  // Whole numbers below ten million in full (1000000, not 1e+06); others in their shortest
  // round-trip form with a short exponent (1e15, 2.5e-7).
  if (x == std::floor(x) && std::abs(x) < 1e7) return std::to_string(static_cast<long long>(x));
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return withShortExponent(std::string(buf, r.ptr));
}

std::optional<std::string> nearest(const std::string& word, const std::vector<std::string>& candidates) {
  if (word.size() > 64) return std::nullopt;  // no key is that long, and the distance costs n·m
  const std::string w = lower(word);
  std::optional<std::string> best;
  std::size_t bestDistance = 0;
  for (const std::string& c : candidates) {
    const std::string lc = lower(c);
    if (lc.size() > w.size() && lc.compare(0, w.size(), w) == 0 && lc[w.size()] == '_') return c;
    const std::size_t d = editDistance(w, lc);
    const std::size_t allowed = w.size() <= 4 ? 1 : w.size() <= 8 ? 2 : 3;
    if (d <= allowed && (!best || d < bestDistance)) {
      best = c;
      bestDistance = d;
    }
  }
  return best;
}

std::vector<std::string> keyPaths(const KeyIndex& schema) {
  std::vector<std::string> paths = {"schema"};
  for (const auto& [section, keys] : schema)
    if (!section.empty())
      for (const std::string& key : keys) paths.push_back(section + "." + key);
  return paths;
}

std::string joinChoices(const std::vector<std::string>& words, const std::string& last) {
  std::string s;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i > 0) s += i + 1 == words.size() ? last : ", ";
    s += words[i];
  }
  return s;
}

void fail(const Document& doc, const Mark& mark, const std::string& keyPath, const std::string& what,
          const std::string& accepted, const std::string& hint) {
  std::string msg = doc.path + ":" + std::to_string(mark.line) + ":" + std::to_string(mark.column) + ": ";
  if (!keyPath.empty()) msg += keyPath + ": ";
  msg += what + "; accepted: " + accepted;
  if (!hint.empty()) msg += "; " + hint;
  badInput(msg);
}

double readNumber(const Document& doc, const Node& node, const std::string& path, const Range& range) {
  const std::string accepted = range.text();
  if (node.kind != Node::Kind::Scalar || !node.plain)
    fail(doc, node.mark, path, numberWhat(node, "a number"), accepted);
  double x = 0;
  switch (parseNumber(node.scalar, x)) {
    case Parsed::NotNumber: fail(doc, node.mark, path, numberWhat(node, "a number"), accepted);
    case Parsed::NonFinite: fail(doc, node.mark, path, quoted(node.scalar) + " is not a finite number", accepted);
    case Parsed::Ok: break;
  }
  if (!range.contains(x)) fail(doc, node.mark, path, shorten(node.scalar) + " is out of range", accepted);
  return x;
}

std::int64_t readInteger(const Document& doc, const Node& node, const std::string& path, std::int64_t lo,
                         std::int64_t hi, const std::string& unit) {
  std::string accepted = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!unit.empty()) accepted += " " + unit;
  if (node.kind != Node::Kind::Scalar || !node.plain)
    fail(doc, node.mark, path, numberWhat(node, "an integer"), accepted);
  double x = 0;
  switch (parseNumber(node.scalar, x)) {
    case Parsed::NotNumber: fail(doc, node.mark, path, numberWhat(node, "an integer"), accepted);
    case Parsed::NonFinite: fail(doc, node.mark, path, quoted(node.scalar) + " is not a finite number", accepted);
    case Parsed::Ok: break;
  }
  // Counts may be written as 3e3; they must still be whole.
  if (x != std::floor(x)) fail(doc, node.mark, path, shorten(node.scalar) + " is not a whole number", accepted);
  if (x < static_cast<double>(lo) || x > static_cast<double>(hi))
    fail(doc, node.mark, path, shorten(node.scalar) + " is out of range", accepted);
  return static_cast<std::int64_t>(x);
}

// ---- MapReader -------------------------------------------------------------------------------------

MapReader::MapReader(const Document& doc, const Node* node, std::string path, std::vector<std::string> allowed,
                     Mark where, const KeyIndex* index)
    : doc_(&doc),
      node_(node),
      path_(std::move(path)),
      mark_(node && !node->isNull() ? node->mark : where),
      index_(index) {
  const std::string acceptedMap = "a map of the keys " + joinChoices(allowed, " and ");
  if (!node || node->isNull()) {
    node_ = nullptr;
    return;
  }
  if (node->kind != Node::Kind::Map) fail(doc, node->mark, path_, "is " + describe(*node) + ", not a map", acceptedMap);

  for (std::size_t i = 0; i < node->entries.size(); ++i) {
    const Node& key = node->entries[i].key;
    if (key.kind != Node::Kind::Scalar)
      fail(doc, key.mark, path_, "a key that is " + describe(key), "plain keys: " + joinChoices(allowed));
    for (std::size_t j = 0; j < i; ++j) {
      const Node& earlier = node->entries[j].key;
      if (earlier.kind == Node::Kind::Scalar && earlier.scalar == key.scalar)
        fail(doc, key.mark, keyPath(shorten(key.scalar)),
             "duplicate key (first at line " + std::to_string(earlier.mark.line) + ", column " +
                 std::to_string(earlier.mark.column) + ")",
             "each key once per map");
    }
    if (std::find(allowed.begin(), allowed.end(), key.scalar) != allowed.end()) continue;

    std::string hint;
    if (auto near = nearest(key.scalar, allowed)) {
      hint = "did you mean '" + *near + "'?";
    } else if (index_) {
      // A key written in the wrong section: suggest where it lives.
      for (const auto& [section, keys] : *index_) {
        if (section == path_) continue;
        if (auto elsewhere = nearest(key.scalar, keys)) {
          hint = "did you mean '" + (section.empty() ? *elsewhere : section + "." + *elsewhere) + "'?";
          break;
        }
      }
    }
    fail(doc, key.mark, keyPath(shorten(key.scalar)), "unknown key " + quoted(key.scalar),
         "one of " + joinChoices(allowed), hint);
  }
}

const Entry* MapReader::find(const std::string& key) const {
  if (!node_) return nullptr;
  for (const Entry& e : node_->entries)
    if (e.key.scalar == key) return &e;
  return nullptr;
}

const Node* MapReader::value(const std::string& key) const {
  const Entry* e = find(key);
  return e ? &e->value : nullptr;
}

Mark MapReader::keyMark(const std::string& key) const {
  const Entry* e = find(key);
  return e ? e->key.mark : mark_;
}

void MapReader::failAt(const std::string& key, const std::string& what, const std::string& accepted,
                       const std::string& hint) const {
  const Entry* e = find(key);
  const Mark m = !e ? mark_ : e->value.isNull() ? e->key.mark : e->value.mark;
  fail(*doc_, m, keyPath(key), what, accepted, hint);
}

double MapReader::number(const std::string& key, double fallback, const Range& range) const {
  const Node* v = present(key);
  if (!v) return fallback;
  if (v->isNull()) failAt(key, "has no value", range.text());
  return readNumber(*doc_, *v, keyPath(key), range);
}

std::int64_t MapReader::integer(const std::string& key, std::int64_t fallback, std::int64_t lo, std::int64_t hi,
                                const std::string& unit) const {
  const Node* v = present(key);
  if (!v) return fallback;
  if (v->isNull())
    failAt(key, "has no value", "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return readInteger(*doc_, *v, keyPath(key), lo, hi, unit);
}

std::uint64_t MapReader::unsignedInteger(const std::string& key, std::uint64_t fallback) const {
  const std::string accepted = "an integer in [0, 18446744073709551615]";
  const Node* v = present(key);
  if (!v) return fallback;
  if (v->isNull()) failAt(key, "has no value", accepted);
  if (v->kind != Node::Kind::Scalar || !v->plain) failAt(key, numberWhat(*v, "an integer"), accepted);
  const std::string& s = v->scalar;
  std::uint64_t x = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
  if (r.ec == std::errc::result_out_of_range) failAt(key, shorten(s) + " is out of range", accepted);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || s.empty())
    failAt(key, numberWhat(*v, "a whole number written in decimal digits"), accepted);
  return x;
}

bool MapReader::boolean(const std::string& key, bool fallback) const {
  const std::string accepted = "true or false";
  const Node* v = present(key);
  if (!v) return fallback;
  if (v->isNull()) failAt(key, "has no value", accepted);
  // YAML 1.2's core schema: yes/no/on/off are YAML 1.1 and too easy to misread.
  if (v->kind == Node::Kind::Scalar && v->plain) {
    if (v->scalar == "true" || v->scalar == "True" || v->scalar == "TRUE") return true;
    if (v->scalar == "false" || v->scalar == "False" || v->scalar == "FALSE") return false;
  }
  failAt(key, "is " + describe(*v) + ", not true or false", accepted);
}

std::string MapReader::string(const std::string& key, const std::string& fallback) const {
  const Node* v = present(key);
  if (!v) return fallback;
  if (v->isNull()) failAt(key, "has no value", "a text");
  if (v->kind != Node::Kind::Scalar) failAt(key, "is " + describe(*v) + ", not a text", "a text");
  return v->scalar;
}

std::size_t MapReader::choice(const std::string& key, std::size_t fallback,
                              const std::vector<std::string>& choices) const {
  const std::string accepted = "one of " + joinChoices(choices);
  const Node* v = present(key);
  if (!v) return fallback;
  if (v->isNull()) failAt(key, "has no value", accepted);
  if (v->kind != Node::Kind::Scalar) failAt(key, "is " + describe(*v) + ", not a name", accepted);
  for (std::size_t i = 0; i < choices.size(); ++i)
    if (v->scalar == choices[i]) return i;
  std::string hint;
  if (auto near = nearest(v->scalar, choices)) hint = "did you mean '" + *near + "'?";
  failAt(key, quoted(v->scalar) + " is not an accepted value", accepted, hint);
}

const Node* MapReader::list(const std::string& key, std::size_t maxItems, const std::string& accepted) const {
  const Node* v = present(key);
  if (!v) return nullptr;
  if (v->isNull()) failAt(key, "has no value", accepted);
  if (v->kind != Node::Kind::Sequence) failAt(key, "is " + describe(*v) + ", not a list", accepted);
  if (v->items.empty()) failAt(key, "is an empty list", accepted);
  if (v->items.size() > maxItems)
    failAt(key, "has " + std::to_string(v->items.size()) + " items, more than " + std::to_string(maxItems), accepted);
  return v;
}

MapReader MapReader::section(const std::string& key, std::vector<std::string> allowed) const {
  const Node* v = present(key);
  return MapReader(*doc_, v, keyPath(key), std::move(allowed), v ? keyMark(key) : mark_, index_);
}

}  // namespace sgf::yaml
