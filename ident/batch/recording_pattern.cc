#include "ident/batch/recording_pattern.h"

#include <algorithm>
#include <filesystem>
#include <regex>
#include <system_error>

namespace hydroid::batch {
namespace {

namespace fs = std::filesystem;

bool is_wildcard(char c) { return c == '*' || c == '?' || c == '{'; }

bool known_key(const std::string& key) {
  const auto& keys = grouping_keys();
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

/// A regular expression for one relative path pattern and the key of each capture group, in order.
struct CompiledPattern {
  std::regex regex;
  std::vector<std::string> keys;
};

bool compile(const std::string& pattern, CompiledPattern* out, std::string* problem) {
  std::string re;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    const char c = pattern[i];
    if (c == '*') {
      re += "[^/]*";
    } else if (c == '?') {
      re += "[^/]";
    } else if (c == '{') {
      const std::size_t close = pattern.find('}', i);
      if (close == std::string::npos) {
        *problem = "unclosed '{' at character " + std::to_string(i + 1) + " of pattern \"" + pattern + "\"";
        return false;
      }
      const std::string key = pattern.substr(i + 1, close - i - 1);
      if (!known_key(key)) {
        *problem = "unknown key {" + key + "} in pattern \"" + pattern + "\"; expected {rig}, {date} or {test}";
        return false;
      }
      if (std::find(out->keys.begin(), out->keys.end(), key) != out->keys.end()) {
        *problem = "key {" + key + "} appears twice in pattern \"" + pattern + "\"";
        return false;
      }
      out->keys.push_back(key);
      re += "([^/]+?)";
      i = close;
    } else {
      if (std::string("\\^$.|+()[]}").find(c) != std::string::npos) re += '\\';
      re += c;
    }
  }
  out->regex = std::regex(re, std::regex::ECMAScript);
  return true;
}

}  // namespace

const std::vector<std::string>& grouping_keys() {
  static const std::vector<std::string> keys = {"rig", "date", "test"};
  return keys;
}

std::vector<PatternMatch> expand_pattern(const std::string& pattern, const std::string& base_dir,
                                         std::string* problem) {
  problem->clear();
  const fs::path full = fs::path(pattern).is_absolute() ? fs::path(pattern) : fs::path(base_dir) / pattern;
  // The folders before the first segment with a wildcard are fixed: the walk starts there.
  fs::path root;
  fs::path rest;
  bool wild = false;
  for (const fs::path& segment : full.lexically_normal()) {
    const std::string s = segment.string();
    wild = wild || std::any_of(s.begin(), s.end(), is_wildcard);
    (wild ? rest : root) /= segment;
  }
  CompiledPattern compiled;
  if (!compile(rest.generic_string(), &compiled, problem)) return {};
  std::vector<PatternMatch> matches;
  std::error_code error;
  if (!wild) {
    if (fs::is_regular_file(root, error)) matches.push_back({root.string(), {}});
    return matches;
  }
  const std::size_t depth = static_cast<std::size_t>(std::distance(rest.begin(), rest.end()));
  fs::recursive_directory_iterator it(root, fs::directory_options::follow_directory_symlink, error);
  if (error) return matches;
  for (; it != fs::recursive_directory_iterator(); it.increment(error)) {
    if (error) break;
    if (static_cast<std::size_t>(it.depth()) + 1 >= depth) it.disable_recursion_pending();
    if (!it->is_regular_file(error)) continue;
    const std::string relative = it->path().lexically_relative(root).generic_string();
    std::smatch m;
    if (!std::regex_match(relative, m, compiled.regex)) continue;
    PatternMatch match;
    match.path = it->path().lexically_normal().string();
    for (std::size_t k = 0; k < compiled.keys.size(); ++k) match.keys[compiled.keys[k]] = m[k + 1].str();
    matches.push_back(std::move(match));
  }
  std::sort(matches.begin(), matches.end(),
            [](const PatternMatch& a, const PatternMatch& b) { return a.path < b.path; });
  return matches;
}

std::string fill_pattern(const std::string& pattern, const std::map<std::string, std::string>& keys,
                         std::string* problem) {
  problem->clear();
  std::string out;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    const char c = pattern[i];
    if (c == '*' || c == '?') {
      *problem = "pattern \"" + pattern + "\" fills from the recording's keys and may hold only {KEY}, not '" +
                 std::string(1, c) + "'";
      return "";
    }
    if (c != '{') {
      out += c;
      continue;
    }
    const std::size_t close = pattern.find('}', i);
    const std::string key = close == std::string::npos ? "" : pattern.substr(i + 1, close - i - 1);
    const auto found = keys.find(key);
    if (close == std::string::npos || found == keys.end()) {
      *problem = "pattern \"" + pattern + "\" names {" + key + "}, which the recording pattern does not capture";
      return "";
    }
    out += found->second;
    i = close;
  }
  return out;
}

}  // namespace hydroid::batch
