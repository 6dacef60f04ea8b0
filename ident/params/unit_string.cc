#include "ident/params/unit_string.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <numeric>

namespace hydroid {
namespace {

struct Exponent {
  long numerator = 1;
  long denominator = 1;
};

Exponent reduced(long numerator, long denominator) {
  if (denominator < 0) {
    numerator = -numerator;
    denominator = -denominator;
  }
  const long g = std::gcd(numerator, denominator);
  return g > 1 ? Exponent{numerator / g, denominator / g} : Exponent{numerator, denominator};
}

Exponent times(Exponent a, Exponent b) {
  return reduced(a.numerator * b.numerator, a.denominator * b.denominator);
}

Exponent plus(Exponent a, Exponent b) {
  return reduced(a.numerator * b.denominator + b.numerator * a.denominator, a.denominator * b.denominator);
}

struct Failed {};  // the string does not follow the grammar

// Combines factors of equal symbol, in order of first appearance.
void accumulate(std::vector<UnitFactor>& into, const UnitFactor& f) {
  for (auto& existing : into) {
    if (existing.symbol == f.symbol) {
      const Exponent sum = plus({existing.numerator, existing.denominator}, {f.numerator, f.denominator});
      existing.numerator = sum.numerator;
      existing.denominator = sum.denominator;
      return;
    }
  }
  into.push_back(f);
}

std::vector<UnitFactor> without_zero_exponents(std::vector<UnitFactor> factors) {
  factors.erase(std::remove_if(factors.begin(), factors.end(), [](const UnitFactor& f) { return f.numerator == 0; }),
                factors.end());
  return factors;
}

class UnitParser {
 public:
  explicit UnitParser(const std::string& s) : s_(s) {}

  std::vector<UnitFactor> parse() {
    std::vector<UnitFactor> out = product();
    if (pos_ != s_.size()) throw Failed{};
    return without_zero_exponents(out);
  }

 private:
  bool at(const char* token) const { return s_.compare(pos_, std::char_traits<char>::length(token), token) == 0; }
  bool at_end() const { return pos_ >= s_.size(); }

  void skip_spaces() {
    while (!at_end() && s_[pos_] == ' ') ++pos_;
  }

  // Consumes a multiplication operator; returns false if none (whitespace alone counts as one
  // when a factor follows).
  bool multiplication() {
    const std::size_t before = pos_;
    skip_spaces();
    for (const char* op : {"*", "\xC2\xB7", "\xE2\x8B\x85", "."}) {
      if (at(op)) {
        pos_ += std::char_traits<char>::length(op);
        skip_spaces();
        return true;
      }
    }
    if (pos_ > before && !at_end() && !at("/") && !at(")")) return true;  // "N s"
    return false;
  }

  std::vector<UnitFactor> product() {
    skip_spaces();
    std::vector<UnitFactor> out;
    for (const auto& f : factor()) accumulate(out, f);
    while (true) {
      const std::size_t before = pos_;
      skip_spaces();
      if (at("/")) {
        ++pos_;
        skip_spaces();
        for (auto f : factor()) {
          f.numerator = -f.numerator;
          accumulate(out, f);
        }
        continue;
      }
      pos_ = before;
      if (!multiplication()) {
        pos_ = before;
        skip_spaces();
        return out;
      }
      for (const auto& f : factor()) accumulate(out, f);
    }
  }

  std::vector<UnitFactor> factor() {
    std::vector<UnitFactor> base;
    bool is_symbol = false;
    if (at("(")) {
      ++pos_;
      base = product();
      if (!at(")")) throw Failed{};
      ++pos_;
    } else if (at("1")) {
      ++pos_;  // dimensionless one, as in "1/s"
    } else {
      base.push_back({symbol(), 1, 1});
      is_symbol = true;
    }
    const Exponent e = exponent(is_symbol);
    for (auto& f : base) {
      const Exponent scaled = times({f.numerator, f.denominator}, e);
      f.numerator = scaled.numerator;
      f.denominator = scaled.denominator;
    }
    return base;
  }

  std::string symbol() {
    const std::size_t start = pos_;
    while (!at_end()) {
      if (std::isalpha(static_cast<unsigned char>(s_[pos_]))) {
        ++pos_;
      } else if (at("\xC2\xB5") || at("\xCE\xBC") || at("\xCE\xA9")) {  // µ (micro sign, Greek mu), Ω
        pos_ += 2;
      } else {
        break;
      }
    }
    if (pos_ == start) throw Failed{};
    return s_.substr(start, pos_ - start);
  }

  Exponent exponent(bool directly_after_symbol) {
    if (at("\xC2\xB2")) {  // ²
      pos_ += 2;
      return {2, 1};
    }
    if (at("\xC2\xB3")) {  // ³
      pos_ += 2;
      return {3, 1};
    }
    if (at("^")) {
      ++pos_;
      if (at("(")) {
        ++pos_;
        Exponent e = number();
        if (at("/")) {
          ++pos_;
          const Exponent d = number();
          if (d.denominator != 1 || d.numerator == 0) throw Failed{};
          e = reduced(e.numerator, e.denominator * d.numerator);
        }
        if (!at(")")) throw Failed{};
        ++pos_;
        return e;
      }
      return number();
    }
    if (directly_after_symbol && !at_end() &&
        (std::isdigit(static_cast<unsigned char>(s_[pos_])) ||
         ((s_[pos_] == '-' || s_[pos_] == '+') && pos_ + 1 < s_.size() &&
          std::isdigit(static_cast<unsigned char>(s_[pos_ + 1]))))) {
      const Exponent e = number();
      if (e.denominator != 1) throw Failed{};  // "m3" style takes integers only
      return e;
    }
    return {1, 1};
  }

  // [+|-] digits [. digits] as an exact fraction.
  Exponent number() {
    bool negative = false;
    if (at("+") || at("-")) {
      negative = s_[pos_] == '-';
      ++pos_;
    }
    long numerator = 0;
    long denominator = 1;
    std::size_t digits = 0;
    auto digit_run = [&](bool fraction) {
      while (!at_end() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) {
        if (++digits > 9) throw Failed{};  // no unit needs more; keeps the fraction exact
        numerator = numerator * 10 + (s_[pos_] - '0');
        if (fraction) denominator *= 10;
        ++pos_;
      }
    };
    digit_run(false);
    if (digits == 0) throw Failed{};
    if (at(".") && pos_ + 1 < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_ + 1]))) {
      ++pos_;
      digit_run(true);
    }
    if (numerator == 0) throw Failed{};  // "m^0" is not a way to write a unit
    return reduced(negative ? -numerator : numerator, denominator);
  }

  const std::string& s_;
  std::size_t pos_ = 0;
};

std::string modelica_factor(const UnitFactor& f, long power) {
  return power == 1 ? f.symbol : f.symbol + std::to_string(power);
}

}  // namespace

std::optional<std::vector<UnitFactor>> parse_unit(const std::string& unit) {
  std::size_t first = unit.find_first_not_of(' ');
  if (first == std::string::npos) return std::vector<UnitFactor>{};
  const std::size_t last = unit.find_last_not_of(' ');
  const std::string trimmed = unit.substr(first, last - first + 1);
  if (trimmed == "-") return std::vector<UnitFactor>{};
  try {
    return UnitParser(trimmed).parse();
  } catch (const Failed&) {
    return std::nullopt;
  }
}

bool same_unit(const std::string& a, const std::string& b) {
  auto pa = parse_unit(a);
  auto pb = parse_unit(b);
  if (!pa || !pb) return a == b;
  auto by_symbol = [](const UnitFactor& x, const UnitFactor& y) { return x.symbol < y.symbol; };
  std::sort(pa->begin(), pa->end(), by_symbol);
  std::sort(pb->begin(), pb->end(), by_symbol);
  return std::equal(pa->begin(), pa->end(), pb->begin(), pb->end(), [](const UnitFactor& x, const UnitFactor& y) {
    return x.symbol == y.symbol && x.numerator == y.numerator && x.denominator == y.denominator;
  });
}

std::optional<std::string> modelica_unit(const std::string& unit) {
  const auto factors = parse_unit(unit);
  if (!factors) return std::nullopt;
  std::vector<std::string> numerator;
  std::vector<std::string> denominator;
  for (const auto& f : *factors) {
    if (f.denominator != 1) return std::nullopt;  // Modelica exponents are integers
    if (f.symbol.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ") != std::string::npos) {
      return std::nullopt;  // µ, Ω: not in Modelica's ASCII unit symbols
    }
    if (f.numerator > 0) {
      numerator.push_back(modelica_factor(f, f.numerator));
    } else {
      denominator.push_back(modelica_factor(f, -f.numerator));
    }
  }
  auto joined = [](const std::vector<std::string>& parts) {
    std::string out;
    for (const auto& p : parts) out += (out.empty() ? "" : ".") + p;
    return out;
  };
  const std::string top = numerator.empty() ? "1" : joined(numerator);
  if (denominator.empty()) return top;
  if (denominator.size() == 1) return top + "/" + denominator.front();
  return top + "/(" + joined(denominator) + ")";
}

}  // namespace hydroid
