#pragma once
// A YAML document as a plain tree of our own types, read from a file with the input limits of the
// campaign schema. yaml-cpp stays inside YamlTree.cc: headers of io/ carry no third-party types.
//
// Why a tree of our own: yaml-cpp keeps duplicate keys but a lookup returns only one of them, so the
// schema walks every entry in file order; and copying the document once, with a node budget, bounds
// what YAML aliases could otherwise multiply.
#include <cstddef>
#include <string>
#include <vector>

namespace sgf::yaml {

/// A position in a file, 1-based (yaml-cpp counts from 0).
struct Mark {
  int line = 1;
  int column = 1;
};

struct Entry;

struct Node {
  enum class Kind { Null, Scalar, Sequence, Map };
  Kind kind = Kind::Null;
  std::string scalar;  // the text of a scalar
  bool plain = true;   // unquoted and untagged: only plain scalars read as numbers or booleans
  Mark mark;
  std::vector<Node> items;     // a sequence's items
  std::vector<Entry> entries;  // a map's entries in file order, duplicates kept

  bool isNull() const { return kind == Kind::Null; }
};

struct Entry {
  Node key;
  Node value;
};

struct Document {
  std::string path;  // as the user named it (or as resolved from a campaign file's folder)
  std::string text;  // verbatim
  Node root;
};

/// Input limits: files larger than this are refused before they are read.
inline constexpr std::size_t kMaxFileBytes = 1 << 20;
/// Nodes in one document after aliases are followed.
inline constexpr std::size_t kMaxNodes = 100'000;

/// Reads and parses `path`. Throws sgf::Error(BadInput) naming the path for a missing, unreadable,
/// non-regular, oversized, binary or non-UTF-8 file, a YAML syntax error (with line and column), more
/// than one document, or too many nodes. `what` names the file's role in messages ("campaign file").
Document readYamlFile(const std::string& path, const std::string& what);

/// The same from text already in memory (tests, and files read by other means).
Document parseYamlText(const std::string& path, std::string text);

/// User text made fit for a one-line message: control characters escaped (\n, \t, \xNN), and
/// anything beyond `max` characters cut to "...".
std::string shorten(const std::string& text, std::size_t max = 40);
/// shorten() between single quotes.
std::string quoted(const std::string& text, std::size_t max = 40);

/// A short description of a node's kind for messages: "a number", "a list", "a map", "no value".
std::string describe(const Node& node);

}  // namespace sgf::yaml
