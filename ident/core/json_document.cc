#include "ident/core/json_document.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "ident/core/nearest_name.h"

namespace hydroid {
namespace {

constexpr char kByteOrderMark[] = "\xEF\xBB\xBF";  // skipped, as nlohmann does; not counted as a column

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// Offset where the text proper starts (after a UTF-8 byte order mark).
std::size_t text_start(const std::string& text) { return text.compare(0, 3, kByteOrderMark) == 0 ? 3 : 0; }

struct Position {
  int line = 0;  ///< 0 = none
  int column = 0;
};

// One step of the line/column count: the position after byte `c`. Columns count UTF-8
// characters, so continuation bytes (10xxxxxx) do not advance them.
void step(Position& p, char c) {
  if (c == '\n') {
    ++p.line;
    p.column = 1;
  } else if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) {
    ++p.column;
  }
}

Position position_of_offset(const std::string& text, std::size_t offset) {
  Position p{1, 1};
  const std::size_t end = offset < text.size() ? offset : text.size();
  for (std::size_t i = text_start(text); i < end; ++i) step(p, text[i]);
  return p;
}

// Start of the JSON token that contains byte `offset` (a string, number or literal; `offset` itself
// for punctuation or whitespace). nlohmann's parse errors point at the last character read, which for
// "unexpected string literal" is the closing quote; a message is clearer at the token's start.
std::size_t token_start(const std::string& text, std::size_t offset) {
  auto is_word = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '-' || c == '+' || c == '.';
  };
  std::size_t pos = text_start(text);
  while (pos < text.size() && pos <= offset) {
    const char c = text[pos];
    if (is_space(c)) {
      ++pos;
      continue;
    }
    const std::size_t start = pos;
    if (c == '"') {
      for (++pos; pos < text.size() && text[pos] != '"'; ++pos) {
        if (text[pos] == '\\') ++pos;
      }
      ++pos;  // closing quote
    } else if (is_word(c)) {
      while (pos < text.size() && is_word(text[pos])) ++pos;
    } else {
      ++pos;  // punctuation
    }
    if (offset < pos) return start;
  }
  return offset;
}

// "[json.exception.parse_error.101] parse error at line 2, column 8: syntax error ..." -> "syntax
// error ..." (the position is given in hydroid's own form; nlohmann's columns count bytes).
std::string parse_error_detail(const std::string& what) {
  const std::size_t at = what.find("parse error");
  if (at == std::string::npos) return what;
  const std::size_t colon = what.find(": ", at);
  return colon == std::string::npos ? what : what.substr(colon + 2);
}

}  // namespace

struct JsonDocument::Index {
  struct Node {
    Position value;
    Position key;  ///< line 0 when the value is not an object member
    std::map<std::string, std::uint32_t> children;  ///< reference token -> node
  };
  std::vector<Node> nodes;  ///< [0] is the root
  std::vector<DuplicateKey> duplicates;
  std::optional<Position> too_deep;     ///< first object or array beyond kMaxJsonNesting
  std::optional<Position> out_of_range; ///< first number literal beyond the range of a double
  std::string out_of_range_literal;

  /// Deepest node on the path of `pointer`, and whether it is the pointer's own.
  std::pair<const Node*, bool> find(const std::string& pointer) const {
    if (nodes.empty()) return {nullptr, false};
    const Node* node = &nodes[0];
    std::size_t pos = 0;
    while (pos < pointer.size()) {
      if (pointer[pos] != '/') return {node, false};
      const std::size_t end = pointer.find('/', pos + 1);
      const std::string raw = pointer.substr(pos + 1, end == std::string::npos ? std::string::npos : end - pos - 1);
      std::string token;
      for (std::size_t i = 0; i < raw.size(); ++i) {
        if (raw[i] == '~' && i + 1 < raw.size() && (raw[i + 1] == '0' || raw[i + 1] == '1')) {
          token += raw[i + 1] == '0' ? '~' : '/';
          ++i;
        } else {
          token += raw[i];
        }
      }
      const auto it = node->children.find(token);
      if (it == node->children.end()) return {node, false};
      node = &nodes[it->second];
      if (end == std::string::npos) break;
      pos = end;
    }
    return {node, true};
  }
};

// Iterative scan (an explicit stack, no recursion): the text's depth cannot reach the call stack.
// Lenient where nlohmann is strict (it validates afterwards); stops at the first malformed token.
struct JsonScanner {
  using Index = JsonDocument::Index;

  JsonScanner(const std::string& text, const std::string& file, Index& out) : text_(text), file_(file), out_(out) {}

  void run() {
    pos_ = text_start(text_);
    out_.nodes.emplace_back();
    std::uint32_t pending = 0;  // node whose value comes next
    enum class Expect { kValue, kKey, kAfterValue } expect = Expect::kValue;
    while (true) {
      skip_space();
      if (expect == Expect::kValue) {
        out_.nodes[pending].value = here_;
        const char c = peek();
        if (c == '{' || c == '[') {
          if (stack_.size() >= static_cast<std::size_t>(kMaxJsonNesting)) {
            out_.too_deep = here_;
            return;
          }
          stack_.push_back({pending, c == '{', 0});
          advance();
          skip_space();
          if (peek() == (c == '{' ? '}' : ']')) {
            advance();
            stack_.pop_back();
            expect = Expect::kAfterValue;
          } else if (c == '{') {
            expect = Expect::kKey;
          } else {
            pending = array_element();
          }
          continue;
        }
        if (c == '"') {
          skip_string();
        } else if (c == '-' || (c >= '0' && c <= '9')) {
          number();
        } else {
          literal();
        }
        expect = Expect::kAfterValue;
      } else if (expect == Expect::kKey) {
        pending = member();
        expect = Expect::kValue;
      } else {
        if (stack_.empty()) return;  // trailing text is nlohmann's to reject
        Frame& top = stack_.back();
        const char c = peek();
        advance();
        if (c == ',') {
          if (top.object) {
            expect = Expect::kKey;
          } else {
            pending = array_element();
            expect = Expect::kValue;
          }
        } else if (c == (top.object ? '}' : ']')) {
          stack_.pop_back();
        } else {
          throw Malformed{};
        }
      }
    }
  }

  struct Malformed {};

 private:
  struct Frame {
    std::uint32_t node;
    bool object;
    std::size_t next_index;  ///< arrays: index of the next element
  };

  std::uint32_t new_node() {
    out_.nodes.emplace_back();
    return static_cast<std::uint32_t>(out_.nodes.size() - 1);
  }

  std::uint32_t array_element() {
    Frame& top = stack_.back();
    const std::uint32_t child = new_node();
    out_.nodes[top.node].children.emplace(std::to_string(top.next_index++), child);
    return child;
  }

  // A key, its ':' and the node for its value. A repeated key's value gets a node of its own that
  // is not linked into the tree, so the first occurrence keeps its positions.
  std::uint32_t member() {
    const Position key_position = here_;
    const std::string key = decoded_string();
    skip_space();
    if (peek() != ':') throw Malformed{};
    advance();
    const std::uint32_t parent = stack_.back().node;
    const std::uint32_t child = new_node();
    out_.nodes[child].key = key_position;
    auto& children = out_.nodes[parent].children;
    const auto [it, inserted] = children.emplace(key, child);
    if (!inserted) {
      JsonDocument::DuplicateKey d;
      d.pointer = pointer_of(key);
      d.key = key;
      d.first = located(out_.nodes[it->second].key);
      d.second = located(key_position);
      out_.duplicates.push_back(std::move(d));
    }
    return child;
  }

  // JSON pointer of `key` in the object on top of the stack (built only for a duplicate's message).
  std::string pointer_of(const std::string& key) const {
    std::string pointer;
    for (std::size_t level = 0; level + 1 < stack_.size(); ++level) {
      for (const auto& [token, index] : out_.nodes[stack_[level].node].children) {
        if (index == stack_[level + 1].node) {
          pointer = json_pointer(pointer, token);
          break;
        }
      }
    }
    return json_pointer(pointer, key);
  }

  SourceLocation located(Position p) const { return {file_, p.line, p.column}; }

  char peek() const {
    if (pos_ >= text_.size()) throw Malformed{};
    return text_[pos_];
  }
  void advance() {
    step(here_, text_[pos_]);
    ++pos_;
  }
  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) advance();
  }

  void skip_string() {
    if (peek() != '"') throw Malformed{};
    advance();
    while (true) {
      const char c = peek();
      advance();
      if (c == '"') return;
      if (c == '\\') {
        peek();
        advance();
      }
    }
  }

  std::string decoded_string() {
    const std::size_t start = pos_;
    skip_string();
    // nlohmann decodes the escapes (\uXXXX, surrogate pairs) exactly as the real parse does.
    try {
      return nlohmann::json::parse(text_.substr(start, pos_ - start)).get<std::string>();
    } catch (const nlohmann::json::exception&) {
      throw Malformed{};
    }
  }

  void number() {
    const Position start_position = here_;
    const std::size_t start = pos_;
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (!((c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E')) break;
      advance();
    }
    if (out_.out_of_range) return;
    const std::string literal = text_.substr(start, pos_ - start);
    if (!std::isfinite(std::strtod(literal.c_str(), nullptr))) {
      out_.out_of_range = start_position;
      out_.out_of_range_literal = literal;
    }
  }

  void literal() {
    for (const std::string word : {"true", "false", "null"}) {
      if (text_.compare(pos_, word.size(), word) == 0) {
        for (std::size_t i = 0; i < word.size(); ++i) advance();
        return;
      }
    }
    throw Malformed{};
  }

  const std::string& text_;
  const std::string& file_;
  Index& out_;
  std::size_t pos_ = 0;
  Position here_{1, 1};
  std::vector<Frame> stack_;
};

JsonDocument::JsonDocument(std::string file) : file_(std::move(file)) {}

JsonDocument::JsonDocument(const std::string& text, std::string file) : file_(std::move(file)) {
  auto index = std::make_shared<Index>();
  try {
    JsonScanner(text, file_, *index).run();
  } catch (const JsonScanner::Malformed&) {
    // Keep the positions found before the malformed part.
  }
  index_ = std::move(index);
}

SourceLocation JsonDocument::at(const std::string& pointer) const {
  if (!index_) return {file_, 0, 0};
  const auto [node, exact] = index_->find(pointer);
  (void)exact;
  if (node == nullptr || node->value.line == 0) return {file_, 0, 0};
  return {file_, node->value.line, node->value.column};
}

SourceLocation JsonDocument::key_at(const std::string& pointer) const {
  if (index_) {
    const auto [node, exact] = index_->find(pointer);
    if (exact && node->key.line > 0) return {file_, node->key.line, node->key.column};
  }
  return at(pointer);
}

bool JsonDocument::contains(const std::string& pointer) const { return index_ && index_->find(pointer).second; }

InputError JsonDocument::error(const std::string& pointer, const std::string& message) const {
  return InputError(at(pointer), "at " + (pointer.empty() ? std::string("/") : pointer) + ": " + message);
}

void JsonDocument::require_known_keys(const nlohmann::json& value, const std::string& pointer,
                                      const std::vector<std::string>& allowed) const {
  if (!value.is_object()) throw error(pointer, "expected an object, found " + std::string(value.type_name()));
  for (const auto& [key, member] : value.items()) {
    (void)member;
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    const std::string near = nearest_name(key, allowed);
    std::string message = "unknown key \"" + key + "\"";
    message += near.empty() ? "; expected one of:" : " (did you mean \"" + near + "\"?); expected one of:";
    for (const auto& a : allowed) message += " " + a;
    throw error(json_pointer(pointer, key), message);
  }
}

const std::vector<JsonDocument::DuplicateKey>& JsonDocument::duplicate_keys() const {
  static const std::vector<DuplicateKey> none;
  return index_ ? index_->duplicates : none;
}

SourceLocation JsonDocument::location_of_offset(const std::string& text, std::size_t offset) const {
  const Position p = position_of_offset(text, offset);
  return {file_, p.line, p.column};
}

struct JsonParser {
  template <typename Json>
  static ParsedJson<Json> parse(const std::string& text, const std::string& file, const JsonFileKind& kind) {
    ParsedJson<Json> out;
    out.document = JsonDocument(text, file);
    const JsonDocument::Index& index = *out.document.index_;
    // Checked before nlohmann builds the value: copies and dumps of it recurse once per level.
    if (index.too_deep) {
      throw InputError({file, index.too_deep->line, index.too_deep->column},
                       kind.name + ": objects and arrays nest deeper than " + std::to_string(kMaxJsonNesting) +
                           " levels here (hydroid reads at most " + std::to_string(kMaxJsonNesting) + ")");
    }
    try {
      out.value = Json::parse(text);
    } catch (const typename Json::parse_error& e) {
      // e.byte is the 1-based index of the last character read. A lexer error ("invalid string: ...;
      // last read: ...") is at that character; an unexpected token is reported at its end, so point
      // at its start instead.
      std::size_t offset = e.byte > 0 ? e.byte - 1 : 0;
      const std::string what = e.what();
      if (what.find("last read:") == std::string::npos) offset = token_start(text, offset);
      throw InputError(out.document.location_of_offset(text, offset),
                       kind.name + " is not valid JSON: " + parse_error_detail(what));
    } catch (const typename Json::out_of_range&) {
      // nlohmann rejects a number literal beyond the range of a double without a position.
      const std::optional<Position> big = index.out_of_range;
      throw InputError(big ? SourceLocation{file, big->line, big->column} : SourceLocation{file, 0, 0},
                       "number out of the range of a double" +
                           (big ? " (" + index.out_of_range_literal + ")" : std::string()) +
                           "; a double holds at most 1.8e308 in magnitude");
    }
    if (!index.duplicates.empty()) {
      const JsonDocument::DuplicateKey& d = index.duplicates.front();
      const std::string parent = d.pointer.substr(0, d.pointer.rfind('/'));
      const auto noun = kind.member_nouns.find(parent);
      const std::string what = noun != kind.member_nouns.end() ? "duplicate " + noun->second + " '" + d.key + "'"
                                                               : "duplicate key \"" + d.key + "\"";
      throw InputError(d.second, what + " (first given at line " + std::to_string(d.first.line) + ", column " +
                                     std::to_string(d.first.column) + ")");
    }
    return out;
  }
};

ParsedJson<nlohmann::json> parse_json(const std::string& text, const std::string& file, const JsonFileKind& kind) {
  return JsonParser::parse<nlohmann::json>(text, file, kind);
}

ParsedJson<nlohmann::ordered_json> parse_ordered_json(const std::string& text, const std::string& file,
                                                      const JsonFileKind& kind) {
  return JsonParser::parse<nlohmann::ordered_json>(text, file, kind);
}

std::string json_pointer(const std::string& parent, const std::string& key) {
  std::string out = parent + "/";
  for (const char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

std::string json_pointer(const std::string& parent, std::size_t index) { return parent + "/" + std::to_string(index); }

}  // namespace hydroid
