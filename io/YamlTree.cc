#include "YamlTree.h"

#include <sys/stat.h>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "Error.h"

namespace sgf::yaml {

namespace {

constexpr const char* kAcceptedFile = "a readable UTF-8 YAML text file of at most 1 MiB";

[[noreturn]] void fileError(const std::string& path, const std::string& what) {
  badInput(path + ": " + what + "; accepted: " + kAcceptedFile);
}

// Returns the byte offset of the first invalid UTF-8 sequence, or npos. Overlong forms, surrogates
// and code points above U+10FFFF are invalid too (RFC 3629).
std::size_t invalidUtf8(const std::string& s) {
  const auto* b = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  std::size_t i = 0;
  while (i < n) {
    const unsigned c = b[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    int len = 0;
    unsigned lo = 0x80, hi = 0xBF;
    if (c >= 0xC2 && c <= 0xDF)
      len = 2;
    else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return i;
    }
    if (i + len > n) return i;
    if (b[i + 1] < lo || b[i + 1] > hi) return i;
    for (int k = 2; k < len; ++k)
      if (b[i + k] < 0x80 || b[i + k] > 0xBF) return i;
    i += len;
  }
  return std::string::npos;
}

// Line and column (1-based) of a byte offset, for messages about the raw text.
Mark markAt(const std::string& s, std::size_t offset) {
  Mark m;
  for (std::size_t i = 0; i < offset && i < s.size(); ++i) {
    if (s[i] == '\n') {
      ++m.line;
      m.column = 1;
    } else {
      ++m.column;
    }
  }
  return m;
}

std::string lineColumn(const Mark& m) {
  return "line " + std::to_string(m.line) + ", column " + std::to_string(m.column);
}

std::string at(const std::string& path, const Mark& m) {
  return path + ":" + std::to_string(m.line) + ":" + std::to_string(m.column);
}

class Converter {
 public:
  explicit Converter(const std::string& path) : path_(path) {}

  Node convert(const YAML::Node& in) {
    if (++count_ > kMaxNodes)
      badInput(path_ + ": more than " + std::to_string(kMaxNodes) +
               " YAML nodes (aliases included); accepted: a campaign-sized document");
    Node out;
    const YAML::Mark m = in.Mark();
    if (m.line >= 0) out.mark = Mark{m.line + 1, m.column + 1};
    // An alias inside the node it names (`a: &x [*x]`) is a cycle: expanding it would recurse until the
    // stack is gone. The ancestors on the current path find it; the depth bound stops what they miss.
    for (const YAML::Node& up : ancestors_)
      if (up.is(in))
        badInput(at(path_, out.mark) + ": a YAML alias refers to a node that contains it; accepted: aliases of "
                                       "complete nodes only");
    if (ancestors_.size() >= kMaxDepth)
      badInput(at(path_, out.mark) + ": YAML nested deeper than " + std::to_string(kMaxDepth) +
               " levels (aliases included); accepted: a campaign-sized document");
    ancestors_.push_back(in);
    struct Pop {
      std::vector<YAML::Node>& v;
      ~Pop() { v.pop_back(); }
    } pop{ancestors_};
    switch (in.Type()) {
      case YAML::NodeType::Scalar:
        out.kind = Node::Kind::Scalar;
        out.scalar = in.Scalar();
        out.plain = in.Tag() == "?";  // "!" marks a quoted scalar, anything else an explicit tag
        break;
      case YAML::NodeType::Sequence:
        out.kind = Node::Kind::Sequence;
        for (const YAML::Node& item : in) out.items.push_back(convert(item));
        break;
      case YAML::NodeType::Map:
        out.kind = Node::Kind::Map;
        for (auto it = in.begin(); it != in.end(); ++it) {
          Entry e;
          e.key = convert(it->first);
          e.value = convert(it->second);
          out.entries.push_back(std::move(e));
        }
        break;
      default: out.kind = Node::Kind::Null; break;
    }
    return out;
  }

 private:
  static constexpr std::size_t kMaxDepth = 200;
  const std::string& path_;
  std::size_t count_ = 0;
  std::vector<YAML::Node> ancestors_;
};

}  // namespace

Document parseYamlText(const std::string& path, std::string text) {
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos)
    fileError(path, "binary file (a NUL byte at " + lineColumn(markAt(text, nul)) + ")");
  if (const std::size_t bad = invalidUtf8(text); bad != std::string::npos)
    fileError(path, "not UTF-8 text (an invalid byte at " + lineColumn(markAt(text, bad)) + ")");

  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::DeepRecursion& e) {
    badInput(at(path, Mark{e.mark.line + 1, e.mark.column + 1}) +
             ": YAML nested too deeply; accepted: a campaign-sized document");
  } catch (const YAML::Exception& e) {
    // e.msg is yaml-cpp's own text without its "error at line" prefix; the mark is ours to print.
    const Mark m = e.mark.line >= 0 ? Mark{e.mark.line + 1, e.mark.column + 1} : Mark{};
    badInput(at(path, m) + ": YAML syntax error: " + e.msg + "; accepted: YAML 1.2 text");
  }
  if (docs.size() > 1) {
    // An empty second document has no mark of its own: point at the end of the text then.
    const YAML::Mark second = docs[1].Mark();
    const Mark m = second.line >= 0 ? Mark{second.line + 1, second.column + 1} : markAt(text, text.size());
    badInput(at(path, m) + ": a second YAML document (after '---'); accepted: exactly one document per file");
  }

  Document doc;
  doc.path = path;
  doc.text = std::move(text);
  if (!docs.empty()) doc.root = Converter(path).convert(docs[0]);
  return doc;
}

Document readYamlFile(const std::string& path, const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) fileError(path, "cannot open the " + what + ": " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) fileError(path, "is a directory, not a " + what);
  if (!S_ISREG(st.st_mode)) fileError(path, "is not a regular file (a device, FIFO or socket)");
  if (static_cast<std::size_t>(st.st_size) > kMaxFileBytes)
    fileError(path, "the " + what + " is " + std::to_string(st.st_size) + " bytes, larger than 1 MiB");

  std::ifstream in(path, std::ios::binary);
  if (!in) fileError(path, "cannot read the " + what + ": " + std::strerror(errno));
  // Read at most one byte past the limit: the file may have grown since stat().
  std::string text(kMaxFileBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) fileError(path, "cannot read the " + what + ": " + std::strerror(errno));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxFileBytes) fileError(path, "the " + what + " is larger than 1 MiB");
  return parseYamlText(path, std::move(text));
}

std::string shorten(const std::string& text, std::size_t max) {
  std::string out;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (out.size() >= max) {
      out += "...";
      break;
    }
    if (c == '\n')
      out += "\\n";
    else if (c == '\t')
      out += "\\t";
    else if (c < 0x20 || c == 0x7f) {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += ch;
    }
  }
  return out;
}

std::string quoted(const std::string& text, std::size_t max) {
  // Appending rather than "'" + s + "'": GCC 12 misreports the latter as an overlapping memcpy.
  std::string out(1, '\'');
  out += shorten(text, max);
  out += '\'';
  return out;
}

std::string describe(const Node& node) {
  switch (node.kind) {
    case Node::Kind::Null: return "no value";
    case Node::Kind::Sequence: return "a list";
    case Node::Kind::Map: return "a map";
    case Node::Kind::Scalar: break;
  }
  return node.plain ? quoted(node.scalar) : "the quoted text " + quoted(node.scalar);
}

}  // namespace sgf::yaml
