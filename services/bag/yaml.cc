#include "services/bag/yaml.h"

#include <cstdint>
#include <cstdlib>

namespace sigmaplan::bag::yaml {
namespace {

struct Line {
  int number{0};
  int indent{0};
  std::string text;  ///< from the first non-space character, trailing spaces removed
};

bool IsSpace(char c) { return c == ' ' || c == '\t'; }

std::string TrimRight(const std::string& s) {
  std::size_t end = s.size();
  while (end > 0 && IsSpace(s[end - 1])) --end;
  return s.substr(0, end);
}

std::string TrimLeft(const std::string& s) {
  std::size_t begin = 0;
  while (begin < s.size() && IsSpace(s[begin])) ++begin;
  return s.substr(begin);
}

bool IsSeqItem(const std::string& text) {
  return text == "-" || (text.size() >= 2 && text[0] == '-' && text[1] == ' ');
}

void AppendUtf8(std::uint32_t cp, std::string* out) {
  if (cp < 0x80) {
    out->push_back(static_cast<char>(cp));
  } else if (cp < 0x800) {
    out->push_back(static_cast<char>(0xC0 | (cp >> 6)));
    out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else if (cp < 0x10000) {
    out->push_back(static_cast<char>(0xE0 | (cp >> 12)));
    out->push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else {
    out->push_back(static_cast<char>(0xF0 | (cp >> 18)));
    out->push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  }
}

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

/// A quoted scalar starting at text[*pos] (the quote); *pos ends after the
/// closing quote.
std::string ParseQuoted(const std::string& text, std::size_t* pos, int line) {
  const char quote = text[*pos];
  std::string out;
  std::size_t i = *pos + 1;
  while (true) {
    if (i >= text.size()) {
      throw YamlError(line, std::string("unterminated ") + (quote == '"' ? "double" : "single") +
                                "-quoted string (multi-line strings are not supported)");
    }
    const char c = text[i];
    if (quote == '\'') {
      if (c == '\'') {
        if (i + 1 < text.size() && text[i + 1] == '\'') {
          out.push_back('\'');
          i += 2;
          continue;
        }
        *pos = i + 1;
        return out;
      }
      out.push_back(c);
      ++i;
      continue;
    }
    if (c == '"') {
      *pos = i + 1;
      return out;
    }
    if (c != '\\') {
      out.push_back(c);
      ++i;
      continue;
    }
    if (i + 1 >= text.size()) {
      throw YamlError(line, "a backslash at the end of a double-quoted string");
    }
    const char e = text[i + 1];
    i += 2;
    // YAML 1.2's escapes (section 5.7).
    static const std::pair<char, std::uint32_t> kEscapes[] = {
        {'0', 0x00}, {'a', 0x07},  {'b', 0x08}, {'t', 0x09}, {'\t', 0x09},  {'n', 0x0A},
        {'v', 0x0B}, {'f', 0x0C},  {'r', 0x0D}, {'e', 0x1B}, {' ', 0x20},   {'"', 0x22},
        {'/', 0x2F}, {'\\', 0x5C}, {'N', 0x85}, {'_', 0xA0}, {'L', 0x2028}, {'P', 0x2029}};
    int hex_digits = e == 'x' ? 2 : e == 'u' ? 4 : e == 'U' ? 8 : 0;
    if (hex_digits == 0) {
      bool known = false;
      for (const auto& [name, cp] : kEscapes) {
        if (name == e) {
          AppendUtf8(cp, &out);
          known = true;
          break;
        }
      }
      if (!known) {
        throw YamlError(line,
                        std::string("unknown escape '\\") + e + "' in a double-quoted string");
      }
    }
    if (hex_digits > 0) {
      std::uint32_t cp = 0;
      for (int k = 0; k < hex_digits; ++k, ++i) {
        const int v = i < text.size() ? HexValue(text[i]) : -1;
        if (v < 0) throw YamlError(line, "a bad hexadecimal escape in a double-quoted string");
        cp = cp * 16 + static_cast<std::uint32_t>(v);
      }
      if (cp > 0x10FFFF) {
        throw YamlError(line, "an escape beyond Unicode in a double-quoted string");
      }
      AppendUtf8(cp, &out);
    }
  }
}

/// After a quoted scalar or key: nothing but spaces and a comment.
void ExpectEnd(const std::string& text, std::size_t pos, int line) {
  while (pos < text.size() && IsSpace(text[pos])) ++pos;
  if (pos < text.size() && text[pos] != '#') {
    throw YamlError(line, "unexpected text after a quoted string: '" + text.substr(pos) + "'");
  }
}

/// A plain scalar's text without its comment (" #...").
std::string StripComment(const std::string& text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '#' && (i == 0 || IsSpace(text[i - 1]))) return TrimRight(text.substr(0, i));
  }
  return text;
}

class Parser {
 public:
  Parser(std::vector<Line> lines, const Limits& limits)
      : lines_(std::move(lines)), limits_(limits) {}

  Node ParseDocument() {
    if (lines_.empty()) return Node{};
    std::size_t i = 0;
    Node root = ParseBlock(&i, lines_[0].indent, 0);
    if (i < lines_.size()) {
      throw YamlError(lines_[i].number, "unexpected indentation or content");
    }
    return root;
  }

 private:
  Node NewNode(Node::Kind kind, int line) {
    if (++nodes_ > limits_.max_nodes) {
      throw YamlError(line, "more than " + std::to_string(limits_.max_nodes) + " values");
    }
    Node n;
    n.kind = kind;
    n.line = line;
    return n;
  }

  Node ParseBlock(std::size_t* i, int indent, int depth) {
    const Line& line = lines_[*i];
    if (depth > limits_.max_depth) {
      throw YamlError(line.number,
                      "nested deeper than " + std::to_string(limits_.max_depth) + " levels");
    }
    if (IsSeqItem(line.text)) return ParseSeq(i, indent, depth);
    std::size_t colon = 0;
    if (FindKeyColon(line.text, line.number, &colon)) return ParseMap(i, indent, depth);
    Node scalar = ParseScalar(line.text, line.number);
    ++*i;
    if (*i < lines_.size() && lines_[*i].indent > indent) {
      throw YamlError(lines_[*i].number, "multi-line plain scalars are not supported");
    }
    return scalar;
  }

  Node ParseSeq(std::size_t* i, int indent, int depth) {
    Node seq = NewNode(Node::Kind::kSeq, lines_[*i].number);
    while (*i < lines_.size() && lines_[*i].indent == indent && IsSeqItem(lines_[*i].text)) {
      Line& line = lines_[*i];
      const std::string rest = TrimLeft(line.text.substr(1));
      if (rest.empty()) {
        ++*i;
        if (*i < lines_.size() && lines_[*i].indent > indent) {
          seq.seq.push_back(ParseBlock(i, lines_[*i].indent, depth + 1));
        } else {
          seq.seq.push_back(NewNode(Node::Kind::kNull, line.number));
        }
        continue;
      }
      // "- key: value": the item's content is a block starting at the
      // column of "key"; what follows at that column belongs to it.
      const int content_indent = indent + static_cast<int>(line.text.size() - rest.size());
      line.indent = content_indent;
      line.text = rest;
      seq.seq.push_back(ParseBlock(i, content_indent, depth + 1));
    }
    return seq;
  }

  Node ParseMap(std::size_t* i, int indent, int depth) {
    Node map = NewNode(Node::Kind::kMap, lines_[*i].number);
    while (*i < lines_.size() && lines_[*i].indent == indent) {
      const Line& line = lines_[*i];
      if (IsSeqItem(line.text)) {
        throw YamlError(line.number, "a sequence item where a mapping key was expected");
      }
      std::size_t colon = 0;
      if (!FindKeyColon(line.text, line.number, &colon)) {
        throw YamlError(line.number, "expected 'key: value', got '" + line.text + "'");
      }
      std::string key;
      const std::string key_text = TrimRight(line.text.substr(0, colon));
      if (!key_text.empty() && (key_text[0] == '"' || key_text[0] == '\'')) {
        std::size_t pos = 0;
        key = ParseQuoted(key_text, &pos, line.number);
      } else {
        key = key_text;
      }
      if (key.empty()) throw YamlError(line.number, "an empty mapping key");
      if (key[0] == '?' || key[0] == '&' || key[0] == '*' || key[0] == '!') {
        throw YamlError(line.number, "complex keys, anchors, aliases and tags are not supported");
      }
      for (const auto& entry : map.map) {
        if (entry.first == key) throw YamlError(line.number, "key '" + key + "' given twice");
      }
      const std::string value = TrimLeft(line.text.substr(colon + 1));
      const int number = line.number;
      ++*i;
      Node child;
      if (StripComment(value).empty()) {
        if (*i < lines_.size() && lines_[*i].indent > indent) {
          child = ParseBlock(i, lines_[*i].indent, depth + 1);
        } else if (*i < lines_.size() && lines_[*i].indent == indent &&
                   IsSeqItem(lines_[*i].text)) {
          child = ParseSeq(i, indent, depth + 1);
        } else {
          child = NewNode(Node::Kind::kNull, number);
        }
      } else {
        child = ParseScalar(value, number);
        if (*i < lines_.size() && lines_[*i].indent > indent) {
          throw YamlError(lines_[*i].number,
                          "unexpected indentation (multi-line values are not supported)");
        }
      }
      map.map.emplace_back(key, std::move(child));
    }
    return map;
  }

  /// Whether `text` is "key: value" or "key:"; *colon is the colon's index.
  static bool FindKeyColon(const std::string& text, int line, std::size_t* colon) {
    std::size_t start = 0;
    if (!text.empty() && (text[0] == '"' || text[0] == '\'')) {
      std::size_t pos = 0;
      ParseQuoted(text, &pos, line);
      while (pos < text.size() && IsSpace(text[pos])) ++pos;
      if (pos < text.size() && text[pos] == ':' &&
          (pos + 1 == text.size() || IsSpace(text[pos + 1]))) {
        *colon = pos;
        return true;
      }
      return false;
    }
    if (!text.empty() && (text[0] == '[' || text[0] == '{')) return false;
    for (std::size_t k = start; k < text.size(); ++k) {
      if (text[k] == '#' && k > 0 && IsSpace(text[k - 1])) return false;
      if (text[k] == ':' && (k + 1 == text.size() || IsSpace(text[k + 1]))) {
        *colon = k;
        return true;
      }
    }
    return false;
  }

  Node ParseScalar(const std::string& text, int line) {
    Node node = NewNode(Node::Kind::kScalar, line);
    const char first = text[0];
    if (first == '"' || first == '\'') {
      std::size_t pos = 0;
      node.scalar = ParseQuoted(text, &pos, line);
      node.quoted = true;
      ExpectEnd(text, pos, line);
      return node;
    }
    const std::string plain = StripComment(text);
    if (plain == "[]") {
      node.kind = Node::Kind::kSeq;
      return node;
    }
    if (plain == "{}") {
      node.kind = Node::Kind::kMap;
      return node;
    }
    if (first == '[' || first == '{') {
      throw YamlError(line, "non-empty flow collections are not supported: '" + plain + "'");
    }
    if (first == '&' || first == '*' || first == '!' || first == '|' || first == '>' ||
        first == '%' || first == '@' || first == '`') {
      throw YamlError(
          line, "anchors, aliases, tags and block scalars are not supported: '" + plain + "'");
    }
    if (plain == "~" || plain == "null" || plain == "Null" || plain == "NULL") {
      node.kind = Node::Kind::kNull;
      return node;
    }
    node.scalar = plain;
    return node;
  }

  std::vector<Line> lines_;
  Limits limits_;
  std::size_t nodes_{0};
};

bool LooksSpecial(const std::string& s) {
  static const char* const kWords[] = {"~",     "null",  "Null",  "NULL", "true", "True", "TRUE",
                                       "false", "False", "FALSE", "yes",  "Yes",  "YES",  "no",
                                       "No",    "NO",    "on",    "On",   "ON",   "off",  "Off",
                                       "OFF",   "y",     "Y",     "n",    "N"};
  for (const char* w : kWords) {
    if (s == w) return true;
  }
  // Numbers (so that a string "5" stays a string for any reader).
  static const char* const kFloats[] = {".inf",  ".Inf",  ".INF",  "-.inf", "-.Inf", "-.INF",
                                        "+.inf", "+.Inf", "+.INF", ".nan",  ".NaN",  ".NAN"};
  for (const char* w : kFloats) {
    if (s == w) return true;
  }
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

}  // namespace

const Node* Node::Find(const std::string& key) const {
  if (kind != Kind::kMap) return nullptr;
  for (const auto& entry : map) {
    if (entry.first == key) return &entry.second;
  }
  return nullptr;
}

Node Parse(const std::string& text, const Limits& limits) {
  if (text.size() > limits.max_bytes) {
    throw YamlError(1, "longer than " + std::to_string(limits.max_bytes) + " bytes");
  }
  std::vector<Line> lines;
  int number = 0;
  std::size_t begin = 0;
  bool started = false;
  while (begin <= text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    std::string raw = text.substr(begin, end - begin);
    begin = end + 1;
    ++number;
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    if (raw.find('\0') != std::string::npos) throw YamlError(number, "a NUL byte");
    std::size_t indent = 0;
    while (indent < raw.size() && raw[indent] == ' ') ++indent;
    const std::string content = TrimRight(raw.substr(indent));
    if (content.empty() || content[0] == '#') continue;
    if (content[0] == '\t') throw YamlError(number, "a tab in the indentation");
    if (!started && (content == "---" || content[0] == '%')) continue;
    if (content == "...") break;
    if (content == "---") throw YamlError(number, "more than one document");
    started = true;
    lines.push_back({number, static_cast<int>(indent), content});
    if (end == text.size()) break;
  }
  return Parser(std::move(lines), limits).ParseDocument();
}

std::string Scalar(const std::string& value) {
  bool plain =
      !value.empty() && !IsSpace(value.front()) && !IsSpace(value.back()) && !LooksSpecial(value);
  if (plain) {
    static const std::string kIndicators = "-?:,[]{}#&*!|>'\"%@`";
    if (kIndicators.find(value[0]) != std::string::npos) plain = false;
  }
  for (std::size_t i = 0; plain && i < value.size(); ++i) {
    const auto c = static_cast<unsigned char>(value[i]);
    if (c < 0x20 || c == 0x7F || c >= 0x80) plain = false;
    if (c == ':' && (i + 1 == value.size() || value[i + 1] == ' ')) plain = false;
    if (c == '#' && i > 0 && value[i - 1] == ' ') plain = false;
  }
  if (plain) return value;
  std::string out = "\"";
  for (const char ch : value) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (c < 0x20 || c == 0x7F) {
          static const char kHex[] = "0123456789abcdef";
          out += "\\x";
          out += kHex[c >> 4];
          out += kHex[c & 0xF];
        } else {
          out += ch;  // UTF-8 passes through
        }
    }
  }
  return out + "\"";
}

}  // namespace sigmaplan::bag::yaml
