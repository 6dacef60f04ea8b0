#include "ident/fit/json_locator.h"

#include <cctype>

namespace hydroid::fit {
namespace {

class Scanner {
 public:
  Scanner(const std::string& text, std::map<std::string, std::pair<int, int>>& out) : s_(text), out_(out) {}

  void value(const std::string& pointer) {
    skip_space();
    if (i_ >= s_.size()) return;
    out_[pointer] = {line_, column_};
    const char c = s_[i_];
    if (c == '{') {
      advance();
      while (true) {
        skip_space();
        if (i_ >= s_.size()) return;
        if (s_[i_] == '}') { advance(); return; }
        if (s_[i_] == ',') { advance(); continue; }
        if (s_[i_] != '"') return;  // not valid JSON: stop quietly, positions so far stay usable
        const std::string key = string();
        skip_space();
        if (i_ < s_.size() && s_[i_] == ':') advance();
        value(json_pointer(pointer, key));
      }
    } else if (c == '[') {
      advance();
      std::size_t index = 0;
      while (true) {
        skip_space();
        if (i_ >= s_.size()) return;
        if (s_[i_] == ']') { advance(); return; }
        if (s_[i_] == ',') { advance(); continue; }
        value(json_pointer(pointer, index++));
      }
    } else if (c == '"') {
      string();
    } else {
      while (i_ < s_.size() && s_[i_] != ',' && s_[i_] != '}' && s_[i_] != ']' &&
             !std::isspace(static_cast<unsigned char>(s_[i_])))
        advance();
    }
  }

 private:
  void advance() {
    if (s_[i_] == '\n') {
      ++line_;
      column_ = 1;
    } else if ((static_cast<unsigned char>(s_[i_]) & 0xC0) != 0x80) {
      ++column_;  // count UTF-8 code points, not continuation bytes
    }
    ++i_;
  }
  void skip_space() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) advance();
  }
  std::string string() {
    std::string out;
    advance();  // opening quote
    while (i_ < s_.size() && s_[i_] != '"') {
      if (s_[i_] == '\\' && i_ + 1 < s_.size()) {
        advance();
        out += s_[i_] == 'n' ? '\n' : s_[i_];  // keys with escapes are rare; good enough for locating
      } else {
        out += s_[i_];
      }
      advance();
    }
    if (i_ < s_.size()) advance();  // closing quote
    return out;
  }

  const std::string& s_;
  std::map<std::string, std::pair<int, int>>& out_;
  std::size_t i_ = 0;
  int line_ = 1;
  int column_ = 1;
};

}  // namespace

JsonLocator::JsonLocator(const std::string& text, std::string file) : file_(std::move(file)) {
  Scanner(text, positions_).value("");
}

SourceLocation JsonLocator::at(const std::string& pointer) const {
  std::string p = pointer;
  while (true) {
    const auto it = positions_.find(p);
    if (it != positions_.end()) return SourceLocation{file_, it->second.first, it->second.second};
    if (p.empty()) return SourceLocation{file_, 0, 0};
    p = p.substr(0, p.rfind('/'));
  }
}

InputError JsonLocator::error(const std::string& pointer, const std::string& message) const {
  return InputError(at(pointer), "at " + (pointer.empty() ? std::string("/") : pointer) + ": " + message);
}

std::string json_pointer(const std::string& parent, const std::string& key) {
  std::string escaped;
  for (const char c : key) {
    if (c == '~')
      escaped += "~0";
    else if (c == '/')
      escaped += "~1";
    else
      escaped += c;
  }
  return parent + "/" + escaped;
}

std::string json_pointer(const std::string& parent, std::size_t index) {
  return parent + "/" + std::to_string(index);
}

std::pair<int, int> line_column(const std::string& text, std::size_t offset) {
  int line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) {
      ++column;
    }
  }
  return {line, column};
}

}  // namespace hydroid::fit
