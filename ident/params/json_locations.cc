#include "ident/params/json_locations.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>

namespace hydroid {
namespace {

// Deeper nesting than any parameter file needs; beyond it the scan stops (nlohmann still parses).
constexpr int kMaxDepth = 256;

struct Stop {};  // malformed text: abandon the scan, keep what was found

class Scanner {
 public:
  Scanner(const std::string& text, JsonLocations& out) : text_(text), out_(out) {}

  void run() {
    if (text_.compare(0, 3, "\xEF\xBB\xBF") == 0) pos_ = 3;  // UTF-8 byte order mark, as nlohmann skips it
    skip_space();
    value("", 0);
  }

 private:
  void skip_space() {
    while (pos_ < text_.size() &&
           (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\n' || text_[pos_] == '\r')) {
      ++pos_;
    }
  }

  char peek() const {
    if (pos_ >= text_.size()) throw Stop{};
    return text_[pos_];
  }

  void value(const std::string& pointer, int depth) {
    if (depth > kMaxDepth) throw Stop{};
    out_.value_offset.emplace(pointer, pos_);
    const char c = peek();
    if (c == '{') {
      object(pointer, depth);
    } else if (c == '[') {
      array(pointer, depth);
    } else if (c == '"') {
      string_literal();
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      number();
    } else {
      literal();
    }
  }

  void object(const std::string& pointer, int depth) {
    ++pos_;  // '{'
    skip_space();
    std::map<std::string, std::size_t> keys_here;
    if (peek() == '}') {
      ++pos_;
      return;
    }
    while (true) {
      skip_space();
      const std::size_t key_start = pos_;
      const std::string key = decoded_string();
      const std::string member = json_pointer_append(pointer, key);
      const auto [it, inserted] = keys_here.emplace(key, key_start);
      if (inserted) {
        out_.key_offset.emplace(member, key_start);
      } else {
        out_.duplicates.push_back({member, it->second, key_start});
      }
      skip_space();
      if (peek() != ':') throw Stop{};
      ++pos_;
      skip_space();
      if (inserted) {
        value(member, depth + 1);
      } else {
        // Scan the repeated member's value without overwriting the first one's positions.
        JsonLocations ignored;
        Scanner inner(text_, ignored);
        inner.pos_ = pos_;
        inner.value(member, depth + 1);
        pos_ = inner.pos_;
        if (!out_.non_finite_number && ignored.non_finite_number) out_.non_finite_number = ignored.non_finite_number;
      }
      skip_space();
      const char c = peek();
      ++pos_;
      if (c == '}') return;
      if (c != ',') throw Stop{};
    }
  }

  void array(const std::string& pointer, int depth) {
    ++pos_;  // '['
    skip_space();
    if (peek() == ']') {
      ++pos_;
      return;
    }
    for (std::size_t index = 0;; ++index) {
      skip_space();
      value(json_pointer_append(pointer, std::to_string(index)), depth + 1);
      skip_space();
      const char c = peek();
      ++pos_;
      if (c == ']') return;
      if (c != ',') throw Stop{};
    }
  }

  // Advances over a string literal (opening quote to closing quote).
  void string_literal() {
    if (peek() != '"') throw Stop{};
    ++pos_;
    while (true) {
      const char c = peek();
      ++pos_;
      if (c == '"') return;
      if (c == '\\') {
        peek();
        ++pos_;
      }
    }
  }

  std::string decoded_string() {
    const std::size_t start = pos_;
    string_literal();
    // Let nlohmann decode the escapes (\uXXXX, surrogate pairs) exactly as the real parse did.
    try {
      return nlohmann::json::parse(text_.substr(start, pos_ - start)).get<std::string>();
    } catch (const nlohmann::json::exception&) {
      throw Stop{};
    }
  }

  void number() {
    const std::size_t start = pos_;
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if ((c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E') {
        ++pos_;
      } else {
        break;
      }
    }
    const std::string literal = text_.substr(start, pos_ - start);
    const double parsed = std::strtod(literal.c_str(), nullptr);
    if (!std::isfinite(parsed) && !out_.non_finite_number) out_.non_finite_number = start;
  }

  void literal() {
    for (const char* word : {"true", "false", "null"}) {
      const std::string w(word);
      if (text_.compare(pos_, w.size(), w) == 0) {
        pos_ += w.size();
        return;
      }
    }
    throw Stop{};
  }

  const std::string& text_;
  JsonLocations& out_;
  std::size_t pos_ = 0;
};

}  // namespace

JsonLocations scan_json_locations(const std::string& text) {
  JsonLocations out;
  try {
    Scanner(text, out).run();
  } catch (const Stop&) {
    // Partial result: positions found before the malformed part.
  }
  return out;
}

std::size_t json_token_start(const std::string& text, std::size_t offset) {
  std::size_t pos = 0;
  auto is_word = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '-' || c == '+' || c == '.';
  };
  while (pos < text.size() && pos <= offset) {
    const char c = text[pos];
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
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

SourceLocation location_of_offset(const std::string& text, std::size_t offset, const std::string& file) {
  SourceLocation where{file, 1, 1};
  const std::size_t end = offset < text.size() ? offset : text.size();
  for (std::size_t i = 0; i < end; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++where.line;
      where.column = 1;
    } else if ((c & 0xC0) != 0x80) {  // not a UTF-8 continuation byte: a new character
      ++where.column;
    }
  }
  return where;
}

std::string json_pointer_append(const std::string& parent, const std::string& token) {
  std::string out = parent + "/";
  for (const char c : token) {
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

}  // namespace hydroid
