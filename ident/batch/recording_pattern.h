#pragma once
// Recording patterns of a batch manifest (docs/batch.md): a path relative to the manifest whose
// file-name parts may hold
//   *        any run of characters but '/' (possibly empty),
//   ?        one character but '/',
//   {KEY}    a non-empty run of characters but '/', captured as the grouping key KEY
//            (rig, date or test; the shortest run that lets the rest match).
// "data/{rig}/{date}_sine.csv" matches data/A/2026-12-01_sine.csv with rig "A", date "2026-12-01".
// A pattern's captures can fill another pattern ("data/{rig}/{date}_check.csv"), so one glob names
// an item's estimation and validation recordings.

#include <map>
#include <string>
#include <vector>

namespace hydroid::batch {

/// The grouping keys a pattern may capture.
const std::vector<std::string>& grouping_keys();

struct PatternMatch {
  std::string path;                         ///< base_dir / the matched relative path, lexically normal
  std::map<std::string, std::string> keys;  ///< captured {KEY} -> text
};

/// Every regular file under `base_dir` matching `pattern` (relative to base_dir, or absolute),
/// sorted by path. Returns "" in `*problem` and the matches, or a message (an unknown or repeated
/// {KEY}, an unclosed brace, a wildcard in a folder that does not exist is not a problem: no match).
std::vector<PatternMatch> expand_pattern(const std::string& pattern, const std::string& base_dir,
                                         std::string* problem);

/// `pattern` with each {KEY} replaced by keys[KEY]; a key missing from `keys` or a wildcard left
/// over gives a message in `*problem` and "".
std::string fill_pattern(const std::string& pattern, const std::map<std::string, std::string>& keys,
                         std::string* problem);

}  // namespace hydroid::batch
