/// Loading, checking and writing the goalkeeper configuration.
///
/// The schema is the structs' visit() members (gk/common/schema.hpp). This file
/// walks it with three visitors: KeyLister (the known keys, for unknown-key
/// errors and suggestions), Loader (YAML tree into a Config, checking every
/// value) and Writer (commented YAML). --set overrides are turned into small YAML
/// trees and go through the same Loader, so a file and the command line are
/// checked by one piece of code.
#include "gk/config/config.hpp"
#include "gk/arm/servo.hpp"
#include "gk/sim/presets.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <optional>
#include <span>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <utility>

namespace gk {
namespace {

// ---------------------------------------------------------------------------
// Text helpers

/// Shortest decimal text that reads back as exactly `x` (std::to_chars guarantees it).
std::string shortest(double x) {
  std::array<char, 400> buf{};  // room for any double in fixed notation
  // People read these files: 0.0006 rather than 6e-04, for everything of a sensible size.
  const double a = std::abs(x);
  const bool fixed = a == 0.0 || (a >= 1e-5 && a < 1e15);
  const auto result = fixed ? std::to_chars(buf.data(), buf.data() + buf.size(), x, std::chars_format::fixed)
                            : std::to_chars(buf.data(), buf.data() + buf.size(), x);
  return std::string(buf.data(), result.ptr);
}

/// A double for the YAML file: keeps a decimal point so that a real-valued key
/// never looks like an integer one (60.0, not 60).
std::string yamlDouble(double x) {
  std::string s = shortest(x);
  if (s.find_first_not_of("-0123456789") == std::string::npos) {
    s += ".0";
  }
  return s;
}

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; });
  return out;
}

bool isDigit(char c) { return c >= '0' && c <= '9'; }
bool isAlpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }

/// A string for the YAML file: plain when no YAML reader could take it for
/// anything else (a number, a bool, null, a comment...), double-quoted otherwise.
std::string yamlString(const std::string& s) {
  static constexpr std::string_view kReserved[] = {"true", "false", "null", "yes", "no", "on", "off", "y", "n"};
  bool plain = !s.empty() && (isAlpha(s.front()) || s.front() == '_') && std::all_of(s.begin(), s.end(), [](char c) {
    return isAlpha(c) || isDigit(c) || c == '_' || c == '-' || c == '.' || c == '/';
  });
  if (plain) {
    const std::string l = lower(s);
    plain = std::find(std::begin(kReserved), std::end(kReserved), l) == std::end(kReserved);
  }
  if (plain) {
    return s;
  }
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 0xf];
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string join(const std::vector<std::string>& items, std::string_view sep) {
  std::string out;
  for (const auto& item : items) {
    if (!out.empty()) {
      out += sep;
    }
    out += item;
  }
  return out;
}

std::string joinPath(const std::string& prefix, std::string_view key) {
  return prefix.empty() ? std::string(key) : prefix + "." + std::string(key);
}

/// Path of element `i` of the list at `path`: "extra_cameras[1]".
std::string elementPath(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

/// A key path as a --set argument spells it: "extra_cameras[1].name" -> "extra_cameras.1.name".
std::string dotted(const std::string& path) {
  std::string out;
  for (const char c : path) {
    if (c == '[') {
      out += '.';
    } else if (c != ']') {
      out += c;
    }
  }
  return out;
}

/// Last component of a dotted key path.
std::string_view leaf(std::string_view path) {
  const auto dot = path.rfind('.');
  return dot == std::string_view::npos ? path : path.substr(dot + 1);
}

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) {
    row[j] = j;
  }
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0U : 1U)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

/// The candidate a typo most likely meant, if any is close enough to be worth
/// suggesting (about one edit in three characters, case ignored).
std::optional<std::string> closest(std::string_view wrong, const std::vector<std::string>& candidates) {
  const std::string w = lower(wrong);
  std::optional<std::string> best;
  std::size_t best_distance = std::max<std::size_t>(1, w.size() / 3) + 1;
  for (const auto& c : candidates) {
    const std::size_t d = editDistance(w, lower(c));
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

// ---------------------------------------------------------------------------
// Key listing

/// Lists the keys of one struct: the names at its own level, or with
/// `recursive` the full dotted path of every key and section below it.
class KeyLister {
 public:
  KeyLister(std::string prefix, bool recursive) : prefix_(std::move(prefix)), recursive_(recursive) {}

  template <class T, class... Rest>
  void value(std::string_view key, T&, const Rest&...) {
    add(key);
  }

  template <class E, std::size_t N>
  void choice(std::string_view key, E&, std::span<const Choice<E>, N>, std::string_view) {
    add(key);
  }

  template <class S>
  void section(std::string_view key, S& s, std::string_view) {
    add(key);
    if (recursive_) {
      KeyLister child(joinPath(prefix_, key), true);
      s.visit(child);
      keys.insert(keys.end(), child.keys.begin(), child.keys.end());
    }
  }

  /// The keys of a list's elements are listed once, as those of an element "[i]".
  template <class S>
  void list(std::string_view key, std::vector<S>&, std::size_t, std::string_view) {
    add(key);
    if (recursive_) {
      KeyLister child(joinPath(prefix_, key) + "[i]", true);
      S element{};
      element.visit(child);
      keys.insert(keys.end(), child.keys.begin(), child.keys.end());
    }
  }

  std::vector<std::string> keys;

 private:
  void add(std::string_view key) { keys.push_back(recursive_ ? joinPath(prefix_, key) : std::string(key)); }

  std::string prefix_;
  bool recursive_;
};

template <class S>
std::vector<std::string> keysOf(S s) {
  KeyLister lister("", false);
  s.visit(lister);
  return lister.keys;
}

/// Every key path of the whole configuration, for suggesting a key that was
/// put in the wrong section.
const std::vector<std::string>& allKeyPaths() {
  static const std::vector<std::string> paths = [] {
    KeyLister lister("", true);
    Config config;
    config.visit(lister);
    return lister.keys;
  }();
  return paths;
}

// ---------------------------------------------------------------------------
// Loading

/// Where the YAML being loaded came from.
struct Source {
  std::string name;  ///< File name, or "--set key=value".
  bool has_lines;    ///< Whether node marks are positions in `name` (not for --set values).
};

/// Full key path -> where its value was last set ("my.yaml:3:17" or "--set ..."),
/// so that a cross-key error can point at the line the user wrote.
using Locations = std::map<std::string, std::string, std::less<>>;

std::string where(const Source& source, const YAML::Mark& mark) {
  if (!source.has_lines || mark.is_null()) {
    return source.name;
  }
  return source.name + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

[[noreturn]] void fail(const std::string& location, const std::string& path, const std::string& message) {
  throw ConfigError(location + ": " + (path.empty() ? "" : path + ": ") + message);
}

/// How a node looks, for "expected X, got Y".
std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return "an empty value";
    case YAML::NodeType::Sequence:
      return "a sequence";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Scalar:
      break;
  }
  std::string text = node.Scalar();
  if (text.size() > 40) {
    text = text.substr(0, 37) + "...";
  }
  return node.Tag() == "!" ? "the quoted string \"" + text + "\"" : text;
}

/// A scalar written without quotes or tags: the only form accepted for numbers
/// and bools, so that "5" (a string) is not silently taken for 5.
bool isPlainScalar(const YAML::Node& node) { return node.IsScalar() && node.Tag() == "?"; }

/// Whether `t` is a decimal number in YAML's core schema ([-+]?digits[.digits][e[-+]digits]).
bool isDecimal(std::string_view t) {
  std::size_t i = 0;
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) {
    ++i;
  }
  std::size_t digits = 0;
  while (i < t.size() && isDigit(t[i])) {
    ++i;
    ++digits;
  }
  if (i < t.size() && t[i] == '.') {
    ++i;
    while (i < t.size() && isDigit(t[i])) {
      ++i;
      ++digits;
    }
  }
  if (digits == 0) {
    return false;
  }
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) {
      ++i;
    }
    std::size_t exponent_digits = 0;
    while (i < t.size() && isDigit(t[i])) {
      ++i;
      ++exponent_digits;
    }
    if (exponent_digits == 0) {
      return false;
    }
  }
  return i == t.size();
}

bool isInteger(std::string_view t) {
  if (!t.empty() && (t.front() == '+' || t.front() == '-')) {
    t.remove_prefix(1);
  }
  return !t.empty() && std::all_of(t.begin(), t.end(), isDigit);
}

bool looksNonFinite(std::string_view t) {
  std::string l = lower(t);
  if (!l.empty() && (l.front() == '+' || l.front() == '-')) {
    l.erase(0, 1);
  }
  return l == ".inf" || l == "inf" || l == "infinity" || l == ".nan" || l == "nan";
}

std::string rangeText(Range r) { return "[" + shortest(r.min) + ", " + shortest(r.max) + "]"; }

/// One key of a YAML map being loaded.
struct Entry {
  std::string key;
  YAML::Node key_node;
  YAML::Node value;

  /// Where an error about the value is reported. An empty value carries the mark
  /// of the token after it (often the next line), so point at its key instead.
  YAML::Mark valueMark() const { return value.IsNull() ? key_node.Mark() : value.Mark(); }
};

/// The tag of the maps an override builds from its key path ("a.b=1" is
/// {a: {b: 1}}), so that a list told "extra_cameras.0.x=1" can tell the path's
/// element index from a map written in YAML where a sequence belongs.
constexpr std::string_view kKeyPathTag = "!gk-key-path";

/// What all Loaders of one source share.
struct Context {
  const Source& source;
  Locations& locations;
  /// A section written with nothing under it ("planner:" with its keys
  /// commented out) is fine in a file; "--set planner=" is a mistake.
  bool empty_sections_ok;
};

/// Reads one YAML map into one config struct; a visitor of the schema.
class Loader {
 public:
  /// Loads `node` (a map, or null for "no keys") into `s`, whose keys live under `prefix`.
  template <class S>
  static void load(const Context& ctx, const std::string& prefix, const YAML::Node& node, S& s) {
    Loader loader(ctx, prefix);
    loader.index(node);
    loader.rejectUnknown(keysOf(s));
    s.visit(loader);
  }

  void value(std::string_view key, double& out, Range range, std::string_view) {
    if (Entry* e = take(key)) {
      out = toDouble(e->value, e->valueMark(), path(key), range);
      record(key, *e);
    }
  }

  void value(std::string_view key, int& out, Range range, std::string_view) {
    if (Entry* e = take(key)) {
      out = toInt(e->value, e->valueMark(), path(key), range);
      record(key, *e);
    }
  }

  void value(std::string_view key, bool& out, std::string_view) {
    if (Entry* e = take(key)) {
      const YAML::Node& n = e->value;
      if (!isPlainScalar(n) || (n.Scalar() != "true" && n.Scalar() != "false")) {
        failAt(e->valueMark(), path(key), "expected true or false, got " + describe(n));
      }
      out = n.Scalar() == "true";
      record(key, *e);
    }
  }

  void value(std::string_view key, std::string& out, std::string_view) {
    if (Entry* e = take(key)) {
      out = toString(e->value, e->valueMark(), path(key));
      record(key, *e);
    }
  }

  template <std::size_t N>
  void value(std::string_view key, std::array<double, N>& out, Range range, std::string_view) {
    if (Entry* e = take(key)) {
      const std::string p = path(key);
      const YAML::Node& n = e->value;
      if (!n.IsSequence() || n.size() != N) {
        failAt(e->valueMark(), p,
               "expected a sequence of " + std::to_string(N) + " numbers, got " +
                   (n.IsSequence() ? "a sequence of " + std::to_string(n.size()) : describe(n)));
      }
      std::array<double, N> parsed{};
      for (std::size_t i = 0; i < N; ++i) {
        const YAML::Node item = n[i];
        parsed[i] = toDouble(item, item.Mark(), p + "[" + std::to_string(i) + "]", range);
      }
      out = parsed;
      record(key, *e);
    }
  }

  void value(std::string_view key, std::vector<std::string>& out, std::string_view) {
    if (Entry* e = take(key)) {
      const std::string p = path(key);
      const YAML::Node& n = e->value;
      if (!n.IsSequence()) {
        failAt(e->valueMark(), p, "expected a sequence of names such as [a, b], got " + describe(n));
      }
      std::vector<std::string> parsed;
      for (std::size_t i = 0; i < n.size(); ++i) {
        const YAML::Node item = n[i];
        parsed.push_back(toString(item, item.Mark(), p + "[" + std::to_string(i) + "]"));
      }
      out = std::move(parsed);
      record(key, *e);
    }
  }

  template <class E, std::size_t N>
  void choice(std::string_view key, E& out, std::span<const Choice<E>, N> choices, std::string_view) {
    if (Entry* e = take(key)) {
      const std::string p = path(key);
      const YAML::Node& n = e->value;
      std::vector<std::string> names;
      for (const auto& c : choices) {
        names.emplace_back(c.name);
      }
      if (!n.IsScalar()) {
        failAt(e->valueMark(), p, "expected one of " + join(names, ", ") + ", got " + describe(n));
      }
      const auto found =
          std::find_if(choices.begin(), choices.end(), [&](const Choice<E>& c) { return c.name == n.Scalar(); });
      if (found == choices.end()) {
        std::string message = "unknown value \"" + n.Scalar() + "\"; valid values: " + join(names, ", ");
        const auto guess = closest(n.Scalar(), names);
        if (guess && names.size() > 1) {
          message += " (did you mean " + *guess + "?)";
        }
        failAt(e->valueMark(), p, message);
      }
      out = found->value;
      record(key, *e);
    }
  }

  template <class S>
  void section(std::string_view key, S& s, std::string_view) {
    if (Entry* e = take(key)) {
      loadSection(e->value, e->valueMark(), path(key), "is a section, not a value", s);
      // A section's keys record their own locations; the section has none.
    }
  }

  /// A sequence of maps replaces the list; each element starts from S's defaults.
  /// An override's key path ("extra_cameras.0.pitch_deg") edits an element instead.
  template <class S>
  void list(std::string_view key, std::vector<S>& out, std::size_t max_items, std::string_view) {
    Entry* e = take(key);
    if (e == nullptr) {
      return;
    }
    const std::string p = path(key);
    const YAML::Node& n = e->value;
    if (n.IsMap() && n.Tag() == kKeyPathTag) {
      editElements(p, n, out);
      return;
    }
    if (!n.IsSequence()) {
      failAt(e->valueMark(), p,
             "is a list: expected a sequence of maps of their keys (" + join(keysOf(S{}), ", ") + "), got " +
                 describe(n) + (n.IsNull() ? " (write [] for an empty list)" : ""));
    }
    if (n.size() > max_items) {
      failAt(n[max_items].Mark(), p,
             "has " + std::to_string(n.size()) + " elements, but at most " + std::to_string(max_items) +
                 " are allowed");
    }
    // The old elements' locations would point a cross-key error at lines that no
    // longer hold the value.
    forgetBelow(p + "[");
    std::vector<S> parsed(n.size());
    for (std::size_t i = 0; i < n.size(); ++i) {
      const YAML::Node item = n[i];
      const std::string item_path = elementPath(p, i);
      // Where an element's default values came from, for cross-key errors about them.
      ctx_.locations[item_path] = where(ctx_.source, item.IsNull() ? e->valueMark() : item.Mark());
      loadSection(item, item.IsNull() ? e->valueMark() : item.Mark(), item_path, "is a list element", parsed[i]);
    }
    out = std::move(parsed);
    record(key, *e);
  }

 private:
  Loader(const Context& ctx, std::string prefix) : ctx_(ctx), prefix_(std::move(prefix)) {}

  [[noreturn]] void failAt(const YAML::Mark& mark, const std::string& p, const std::string& message) const {
    fail(where(ctx_.source, mark), p, message);
  }

  std::string path(std::string_view key) const { return joinPath(prefix_, key); }

  /// Loads a section or list element at `p` from `n`; `what` says which it is.
  template <class S>
  void loadSection(const YAML::Node& n, const YAML::Mark& mark, const std::string& p, const std::string& what, S& s) {
    if (n.IsNull() && ctx_.empty_sections_ok) {
      return;
    }
    if (!n.IsMap()) {
      failAt(mark, p, what + ": expected a map of its keys (" + join(keysOf(s), ", ") + "), got " + describe(n));
    }
    load(ctx_, p, n, s);
  }

  /// Applies the {index: value} map an override's key path made to the list at `p`.
  template <class S>
  void editElements(const std::string& p, const YAML::Node& n, std::vector<S>& out) {
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string& text = it->first.Scalar();
      const YAML::Mark mark = it->first.Mark();
      if (text.empty() || !std::all_of(text.begin(), text.end(), isDigit)) {
        failAt(mark, p,
               "is a list: the key path needs an element index after it (e.g. " + dotted(p) + ".0.key), got \"" +
                   text + "\"");
      }
      std::size_t i = 0;
      const auto result = std::from_chars(text.data(), text.data() + text.size(), i);
      if (result.ec != std::errc{} || i >= out.size()) {
        failAt(mark, p,
               "index " + text + " is beyond the end of the list, which has " + std::to_string(out.size()) +
                   (out.size() == 1 ? " element" : " elements") +
                   " (indices start at 0); to add elements set the whole list, e.g. " + dotted(p) + "=[{...}]");
      }
      loadSection(it->second, mark, elementPath(p, i), "is a list element", out[i]);
    }
  }

  /// Drops the recorded locations of every key path starting with `prefix`.
  void forgetBelow(const std::string& prefix) {
    auto it = ctx_.locations.lower_bound(prefix);
    while (it != ctx_.locations.end() && it->first.compare(0, prefix.size(), prefix) == 0) {
      it = ctx_.locations.erase(it);
    }
  }

  void index(const YAML::Node& node) {
    if (node.IsNull()) {
      return;
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key_node = it->first;
      if (!key_node.IsScalar()) {
        failAt(key_node.Mark(), prefix_, "keys must be names, got " + describe(key_node));
      }
      const std::string& key = key_node.Scalar();
      // A hash index, not a search of the entries so far: a section of 100 000 keys was
      // quadratic (32 s to refuse).
      const auto [previous, fresh] = by_key_.try_emplace(key, entries_.size());
      if (!fresh) {
        failAt(key_node.Mark(), path(key),
               "duplicate key (first set at " + where(ctx_.source, entries_[previous->second].key_node.Mark()) + ")");
      }
      entries_.push_back(Entry{key, key_node, it->second});
    }
  }

  /// Runs before any value is read so that a typo is reported as such, not
  /// hidden behind whatever else is wrong in the section.
  void rejectUnknown(const std::vector<std::string>& known) const {
    for (const Entry& e : entries_) {
      if (std::find(known.begin(), known.end(), e.key) != known.end()) {
        continue;
      }
      std::string message = "unknown key";
      if (const auto guess = closest(e.key, known)) {
        message += "; did you mean " + path(*guess) + "?";
      } else {
        // A known key in another section is the next most likely intent.
        std::vector<std::string> elsewhere;
        for (const auto& p : allKeyPaths()) {
          if (lower(leaf(p)) == lower(e.key)) {
            elsewhere.push_back(p);
          }
        }
        if (!elsewhere.empty()) {
          message += "; did you mean " + join(elsewhere, " or ") + "?";
        } else {
          message += "; known keys here: " + join(known, ", ");
        }
      }
      failAt(e.key_node.Mark(), path(e.key), message);
    }
  }

  /// The entry for `key`, or null when the YAML leaves it at its current value.
  Entry* take(std::string_view key) {
    const auto it = by_key_.find(std::string(key));
    return it == by_key_.end() ? nullptr : &entries_[it->second];
  }

  void record(std::string_view key, const Entry& e) { ctx_.locations[path(key)] = where(ctx_.source, e.valueMark()); }

  double toDouble(const YAML::Node& n, const YAML::Mark& mark, const std::string& p, Range range) const {
    if (!isPlainScalar(n)) {
      failAt(mark, p, "expected a number, got " + describe(n));
    }
    const std::string& text = n.Scalar();
    if (looksNonFinite(text)) {
      failAt(mark, p, text + " is not a finite number");
    }
    if (!isDecimal(text)) {
      failAt(mark, p, "expected a number, got " + describe(n));
    }
    // from_chars takes no leading '+', which YAML allows.
    const std::string_view digits = text.front() == '+' ? std::string_view(text).substr(1) : text;
    double x = 0.0;
    const auto result = std::from_chars(digits.data(), digits.data() + digits.size(), x);
    if (result.ec != std::errc{} || result.ptr != digits.data() + digits.size() || !std::isfinite(x)) {
      failAt(mark, p, text + " cannot be represented as a finite double");
    }
    if (!(x >= range.min && x <= range.max)) {
      failAt(mark, p, text + " is out of range " + rangeText(range));
    }
    return x;
  }

  int toInt(const YAML::Node& n, const YAML::Mark& mark, const std::string& p, Range range) const {
    if (!isPlainScalar(n) || !isInteger(n.Scalar())) {
      failAt(mark, p, "expected an integer, got " + describe(n));
    }
    const std::string& text = n.Scalar();
    const std::string_view digits = text.front() == '+' ? std::string_view(text).substr(1) : text;
    long long x = 0;
    const auto result = std::from_chars(digits.data(), digits.data() + digits.size(), x);
    if (result.ec != std::errc{} || static_cast<double>(x) < range.min || static_cast<double>(x) > range.max) {
      failAt(mark, p, text + " is out of range " + rangeText(range));
    }
    // Every schema range lies within int, so the range check makes this exact.
    return static_cast<int>(x);
  }

  std::string toString(const YAML::Node& n, const YAML::Mark& mark, const std::string& p) const {
    if (!n.IsScalar()) {
      failAt(mark, p, "expected a name, got " + describe(n) + " (write \"\" for an empty name)");
    }
    return n.Scalar();
  }

  const Context& ctx_;
  std::string prefix_;
  std::vector<Entry> entries_;
  std::unordered_map<std::string, std::size_t> by_key_;  ///< Index into entries_.
};

/// Loads a whole document (a map of sections, or null for "nothing changed").
void loadDocument(const Context& ctx, const YAML::Node& document, Config& config) {
  if (document.IsNull()) {
    return;
  }
  if (!document.IsMap()) {
    fail(where(ctx.source, document.Mark()), "",
         "expected a map of sections (" + join(keysOf(Config{}), ", ") + "), got " + describe(document));
  }
  try {
    Loader::load(ctx, "", document, config);
  } catch (const YAML::Exception& e) {
    // The loader reads nodes without conversions that throw; this is a safety
    // net so that a yaml-cpp surprise still names the source.
    fail(where(ctx.source, e.mark), "", std::string("cannot read the YAML: ") + e.msg);
  }
}

std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) {
    return {};
  }
  const auto last = s.find_last_not_of(" \t");
  return std::string(s.substr(first, last - first + 1));
}

YAML::Node nested(const std::vector<std::string>& parts, std::size_t i, const YAML::Node& value) {
  if (i == parts.size()) {
    return value;
  }
  YAML::Node map(YAML::NodeType::Map);
  map.SetTag(std::string(kKeyPathTag));
  map[parts[i]] = nested(parts, i + 1, value);
  return map;
}

/// Applies "a.b.c=value" by loading the YAML tree {a: {b: {c: value}}}. A list in
/// the path takes the next component as an element index ("extra_cameras.0.name").
/// `origin`: what the assignment is, for messages ("--set k=v" when empty).
void applyOverride(const std::string& assignment, Config& config, Locations& locations, const std::string& origin = "") {
  const Source source{origin.empty() ? "--set " + assignment : origin, false};
  const auto eq = assignment.find('=');
  if (eq == std::string::npos) {
    fail(source.name, "", "expected key.path=value, e.g. planner.outer_radius=0.2");
  }
  const std::string path = trim(std::string_view(assignment).substr(0, eq));
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto dot = path.find('.', start);
    parts.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (parts.back().empty()) {
      fail(source.name, "", "\"" + path + "\" is not a key path (names joined by dots)");
    }
    if (dot == std::string::npos) {
      break;
    }
    start = dot + 1;
  }
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    fail(source.name, path, "cannot parse the value as YAML: " + e.msg);
  }
  const Context ctx{source, locations, false};
  loadDocument(ctx, nested(parts, 0, value), config);
}

// ---------------------------------------------------------------------------
// Cross-key checks

/// A relation between keys that does not hold. `keys` are the paths involved,
/// the one most likely at fault first.
struct Violation {
  std::vector<std::string> keys;
  std::string message;
};

/// `subject` is the path the message is about, when more precise than a key
/// (an element of a list).
[[noreturn]] void violated(std::vector<std::string> keys, const std::string& text, std::string subject = {}) {
  if (subject.empty()) {
    subject = keys.front();
  }
  throw Violation{std::move(keys), subject + ": " + text};
}

void checkMinMax(double min, double max, const std::string& min_path, const std::string& max_path) {
  if (!(min <= max)) {
    violated({min_path, max_path}, shortest(min) + " must not exceed " + max_path + " (" + shortest(max) + ")");
  }
}

void checkLess(double a, double b, const std::string& a_path, const std::string& b_path) {
  if (!(a < b)) {
    violated({a_path, b_path}, shortest(a) + " must be less than " + b_path + " (" + shortest(b) + ")");
  }
}

/// The relations within one camera, whose keys are under `prefix`.
void checkCamera(const CameraConfig& camera, const std::string& prefix) {
  checkLess(camera.min_range, camera.max_range, prefix + ".min_range", prefix + ".max_range");
}

void checkRelations(const Config& c) {
  const VolumeMask& v = c.vision.volume;
  checkMinMax(v.x_min, v.x_max, "vision.volume.x_min", "vision.volume.x_max");
  checkMinMax(v.y_min, v.y_max, "vision.volume.y_min", "vision.volume.y_max");
  checkMinMax(v.z_min, v.z_max, "vision.volume.z_min", "vision.volume.z_max");

  // Logs, messages and per-camera data are told apart by the camera's name.
  std::vector<std::pair<std::string, const CameraConfig*>> cameras{{"camera", &c.camera}};
  for (std::size_t i = 0; i < c.extra_cameras.size(); ++i) {
    cameras.emplace_back(elementPath("extra_cameras", i), &c.extra_cameras[i]);
  }
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    checkCamera(*cameras[i].second, cameras[i].first);
    for (std::size_t k = 0; k < i; ++k) {
      if (cameras[k].second->name == cameras[i].second->name) {
        violated({cameras[i].first + ".name", cameras[k].first + ".name"},
                 "\"" + cameras[i].second->name + "\" is also " + cameras[k].first +
                     ".name; each camera needs its own name");
      }
    }
  }

  // The range-dependent subpixels are relative to the camera's own (a factor 1 + slope
  // * beyond / subpixel): a camera with subpixel 0 has none to grow from.
  for (const auto& [slope, key] : {std::pair{c.sim.render.depth_subpixel_slope, "sim.render.depth_subpixel_slope"},
                                   std::pair{c.sim.camera_model.depth_subpixel_slope, "sim.camera_model.depth_subpixel_slope"}}) {
    for (const auto& [path, cam] : cameras) {
      if (slope > 0.0 && !(cam->subpixel > 0.0))
        violated({key, path + ".subpixel"}, shortest(slope) + " grows the camera's subpixel with range, but " + path +
                                                ".subpixel is 0; set it (Intel's 0.08) or the slope to 0");
    }
  }

  checkLess(c.planner.inner_radius, c.planner.outer_radius, "planner.inner_radius", "planner.outer_radius");
  const TrackerConfig& t = c.planner.tracker;
  checkLess(t.odds_remove, t.odds_max, "planner.tracker.odds_remove", "planner.tracker.odds_max");
  // Odds are clamped to odds_max, so a higher confirmation level is never reached
  // and a new ball starting outside [remove, max] is dropped or clamped at once.
  checkMinMax(t.odds_confirm, t.odds_max, "planner.tracker.odds_confirm", "planner.tracker.odds_max");
  checkMinMax(t.odds_initial, t.odds_max, "planner.tracker.odds_initial", "planner.tracker.odds_max");
  checkMinMax(t.odds_remove, t.odds_initial, "planner.tracker.odds_remove", "planner.tracker.odds_initial");
  // The planner's goal is the simulated one: a planner guarding another width defends the
  // wrong goal (widen the threat with planner.intercept.threat_margin instead).
  if (c.planner.intercept.goal_half_width != c.sim.shots.goal_half_width) {
    violated({"planner.intercept.goal_half_width", "sim.shots.goal_half_width"},
             shortest(c.planner.intercept.goal_half_width) + " m differs from sim.shots.goal_half_width (" +
                 shortest(c.sim.shots.goal_half_width) + " m); they describe the same goal");
  }
  if (c.planner.filter.timestamps == TimestampSource::Arrival && c.planner.filter.camera_latency != c.camera.latency) {
    violated({"planner.filter.camera_latency", "camera.latency"},
             shortest(c.planner.filter.camera_latency) + " s differs from camera.latency (" +
                 shortest(c.camera.latency) + " s); with timestamps: arrival they are the same delay");
  }
  if (c.planner.intercept.ball_radius != c.sim.ball.radius) {
    violated({"planner.intercept.ball_radius", "sim.ball.radius"},
             shortest(c.planner.intercept.ball_radius) + " m differs from sim.ball.radius (" +
                 shortest(c.sim.ball.radius) + " m); they describe the same balls");
  }

  const std::pair<const char*, const JointConfig*> joints[] = {
      {"arm.shoulder", &c.arm.shoulder}, {"arm.elbow", &c.arm.elbow}, {"arm.wrist", &c.arm.wrist}};
  for (std::size_t i = 0; i < std::size(joints); ++i) {
    const std::string name = joints[i].first;
    const JointConfig& j = *joints[i].second;
    checkMinMax(j.min_deg, j.max_deg, name + ".min_deg", name + ".max_deg");
    if (j.direction != 1 && j.direction != -1) {
      violated({name + ".direction"}, "must be +1 or -1, got " + std::to_string(j.direction));
    }
    // The servo turns to direction * joint angle + zero_offset_deg, and its position register
    // holds ticks 0 .. ticks - 1 over its range (MX-28 360 deg, AX-12A 300 deg): limits
    // beyond either end cannot be commanded (the driver refuses them when it opens the bus).
    {
      // As the driver finds them (gk::limitTicks): the ticks inside the limits, rounded inwards.
      const ServoModelData& servo = servoModelData(j.model);
      const auto [lo, hi] = limitTicks(servo, j);
      const double deg_per_tick = radToDeg(servo.radPerTick());
      const auto deg = [&](double ticks) { return shortest(std::round(ticks * deg_per_tick * 100.0) / 100.0); };
      const double a = (j.direction * degToRad(j.min_deg) + degToRad(j.zero_offset_deg)) / servo.radPerTick();
      const double b = (j.direction * degToRad(j.max_deg) + degToRad(j.zero_offset_deg)) / servo.radPerTick();
      if (lo < 0.0 || hi > servo.ticks - 1 || lo > hi)
        violated({name + ".zero_offset_deg", name + ".min_deg", name + ".max_deg"},
                 "put the servo at " + deg(std::min(a, b)) + " .. " + deg(std::max(a, b)) + " deg, beyond the " +
                     std::string(servo.name) + "'s 0 .. " + deg(servo.ticks - 1) +
                     " deg; the zero offset must leave the joint's limits inside the servo's range");
    }   // The servos share one bus, where an id addresses exactly one servo.
    for (std::size_t k = 0; k < i; ++k) {
      if (joints[k].second->id == j.id) {
        violated({name + ".id", std::string(joints[k].first) + ".id"},
                 std::to_string(j.id) + " is also " + joints[k].first + ".id; each servo needs its own id");
      }
    }
  }

  // The arm parks at home with torque on until it gets there: a home outside a joint's
  // limits is never reached, and the arm would stop short of it and let go.
  const std::pair<const char*, double> home[] = {
      {"arm.home.shoulder_deg", c.arm.home.shoulder_deg}, {"arm.home.elbow_deg", c.arm.home.elbow_deg},
      {"arm.home.wrist_deg", c.arm.home.wrist_deg}};
  for (std::size_t i = 0; i < std::size(joints); ++i) {
    const std::string name = joints[i].first;
    const JointConfig& j = *joints[i].second;
    if (!(home[i].second >= j.min_deg && home[i].second <= j.max_deg))
      violated({home[i].first, name + ".min_deg", name + ".max_deg"},
               shortest(home[i].second) + " deg is outside the joint's limits " + shortest(j.min_deg) + ".." +
                   shortest(j.max_deg) + " deg; the arm could not park there");
  }

  // The detector's morphology kernels are centred squares, and each colour range must hold
  // some colour (hue wraps through red; saturation and value do not).
  const DetectorConfig& d = c.vision.detector;
  for (const auto& [k, key] : {std::pair{d.dilate_1, "vision.detector.dilate_1"}, std::pair{d.erode_1, "vision.detector.erode_1"},
                               std::pair{d.erode_2, "vision.detector.erode_2"}, std::pair{d.dilate_2, "vision.detector.dilate_2"},
                               std::pair{d.erode_3, "vision.detector.erode_3"}})
    if (k % 2 == 0) violated({key}, std::to_string(k) + " px is even; a kernel has a centre pixel, so its size is odd");
  for (const auto& [r, key] : {std::pair{&d.green, std::string("vision.detector.green")},
                               std::pair{&d.blue, std::string("vision.detector.blue")},
                               std::pair{&d.orange, std::string("vision.detector.orange")}}) {
    checkMinMax(r->s_min, r->s_max, key + ".s_min", key + ".s_max");
    checkMinMax(r->v_min, r->v_max, key + ".v_min", key + ".v_max");
  }

  // The rendered scene: a felt with an area and a light from somewhere.
  const RenderConfig& render = c.sim.render;
  checkLess(render.felt_x_min, render.felt_x_max, "sim.render.felt_x_min", "sim.render.felt_x_max");
  checkLess(render.felt_y_min, render.felt_y_max, "sim.render.felt_y_min", "sim.render.felt_y_max");
  {
    const auto& l = render.light_direction;
    if (!(l[0] * l[0] + l[1] * l[1] + l[2] * l[2] > 1e-18))
      violated({"sim.render.light_direction"}, "[0, 0, 0] has no direction; give the way the light comes from");
  }
  checkMinMax(render.hole_cluster_min_pixels, render.hole_cluster_mean_pixels, "sim.render.hole_cluster_min_pixels",
              "sim.render.hole_cluster_mean_pixels");

  const BallConfig& b = c.sim.ball;
  checkMinMax(b.rolling_decel_min, b.rolling_decel_max, "sim.ball.rolling_decel_min", "sim.ball.rolling_decel_max");
  checkMinMax(b.seam_x_min, b.seam_x_max, "sim.ball.seam_x_min", "sim.ball.seam_x_max");
  const ShotConfig& s = c.sim.shots;
  checkMinMax(s.release_distance_min, s.release_distance_max, "sim.shots.release_distance_min",
              "sim.shots.release_distance_max");
  checkMinMax(s.speed_min, s.speed_max, "sim.shots.speed_min", "sim.shots.speed_max");
  checkMinMax(s.balls_per_shot_min, s.balls_per_shot_max, "sim.shots.balls_per_shot_min",
              "sim.shots.balls_per_shot_max");
  {
    double weight = 0.0;
    for (int k = s.balls_per_shot_min; k <= s.balls_per_shot_max; ++k)
      weight += s.balls_per_shot_weights[static_cast<std::size_t>(std::clamp(k, 1, 3) - 1)];
    if (!(weight > 0.0))
      violated({"sim.shots.balls_per_shot_weights", "sim.shots.balls_per_shot_min", "sim.shots.balls_per_shot_max"},
               "every count from " + std::to_string(s.balls_per_shot_min) + " to " +
                   std::to_string(s.balls_per_shot_max) + " balls has weight 0: no shot could be thrown");
  }
  checkMinMax(s.release_slip_min, s.release_slip_max, "sim.shots.release_slip_min", "sim.shots.release_slip_max");
  checkMinMax(s.hand_time_min, s.hand_time_max, "sim.shots.hand_time_min", "sim.shots.hand_time_max");
  checkMinMax(s.lying_balls_min, s.lying_balls_max, "sim.shots.lying_balls_min", "sim.shots.lying_balls_max");
  checkMinMax(s.lying_distance_min, s.lying_distance_max, "sim.shots.lying_distance_min",
              "sim.shots.lying_distance_max");
  // Lying balls are placed beyond the arm's sweep (a ball there would start inside the
  // paddle or a link); what remains of lying_distance_min..max must not be empty.
  const double keep_clear = c.arm.sweepRadius() + b.radius;
  if (s.lying_balls_max > 0 && !(s.lying_distance_max > keep_clear)) {
    violated({"sim.shots.lying_distance_max", "arm.upper_length", "arm.fore_length"},
             shortest(s.lying_distance_max) + " m is within the arm's sweep (" + shortest(keep_clear) +
                 " m: arm.upper_length + fore_length + paddle_offset + half paddle_width + sim.ball.radius); no "
                 "lying ball could be placed outside the arm");
  }

  // The detector tells balls apart by colour, so the colours are a set drawn
  // from the ones it knows, and a shot cannot roll more balls than there are colours.
  const std::vector<std::string> known{"green", "blue", "orange"};
  const auto& colors = c.sim.colors;
  if (colors.empty()) {
    violated({"sim.colors"}, "needs at least one colour (" + join(known, ", ") + ")");
  }
  for (std::size_t i = 0; i < colors.size(); ++i) {
    const std::string item = "sim.colors[" + std::to_string(i) + "]";
    if (std::find(known.begin(), known.end(), colors[i]) == known.end()) {
      violated({"sim.colors"}, "unknown colour \"" + colors[i] + "\"; valid colours: " + join(known, ", "), item);
    }
    if (std::find(colors.begin(), colors.begin() + static_cast<std::ptrdiff_t>(i), colors[i]) !=
        colors.begin() + static_cast<std::ptrdiff_t>(i)) {
      violated({"sim.colors"}, "repeats \"" + colors[i] + "\"; each ball needs its own colour", item);
    }
  }
  if (static_cast<std::size_t>(s.balls_per_shot_max) > colors.size()) {
    violated({"sim.shots.balls_per_shot_max", "sim.colors"},
             std::to_string(s.balls_per_shot_max) + " exceeds the number of sim.colors (" + std::to_string(colors.size()) +
                 "); each ball of a shot has its own colour");
  }
}

/// Where `key` was set. With `enclosing`, a key that a list element left at its
/// default counts as set where the element (or failing that the list) was written.
Locations::const_iterator findLocation(const Locations& locations, std::string key, bool enclosing) {
  while (true) {
    const auto it = locations.find(key);
    if (it != locations.end() || !enclosing) {
      return it;
    }
    const auto cut = key.find_last_of(".[");
    if (cut == std::string::npos) {
      return locations.end();
    }
    key.erase(cut);
  }
}

/// The violation, prefixed with where the first involved key was set, and
/// noting where the others were set, so the user finds the lines to change.
std::string locate(const Violation& v, const Locations& locations) {
  std::string prefix;
  std::vector<std::string> notes;
  for (const auto& key : v.keys) {
    // Notes name only where keys were really written.
    const auto it = findLocation(locations, key, prefix.empty());
    if (it == locations.end()) {
      continue;
    }
    if (prefix.empty()) {
      prefix = it->second;
    } else if (it->second != prefix) {
      notes.push_back(key + " was set at " + it->second);
    }
  }
  std::string message = (prefix.empty() ? std::string("built-in defaults") : prefix) + ": " + v.message;
  if (!notes.empty()) {
    message += "; " + join(notes, "; ");
  }
  return message;
}

/// The layers in order: built-in defaults, the preset's settings (sim.preset), the
/// command's own defaults (`beneath`), the file, the overrides. `relations`: check the keys
/// against each other at the end.
Config loadLayers(const std::optional<std::string>& yaml, const std::string& source_name,
                  const std::vector<std::string>& overrides, const std::vector<std::string>& beneath,
                  SimPreset preset, bool relations) {
  Config config;
  Locations locations;
  // Where these layers set a key is recorded too, so that a relation they break names
  // them ("sim.preset=realistic (sim.shots.lying_balls_max=1)"), not "built-in defaults".
  for (const std::string_view setting : presetSettings(preset)) {
    applyOverride(std::string(setting), config, locations,
                  "sim.preset=" + std::string(choiceName(kSimPresetChoices, preset)) + " (" + std::string(setting) + ")");
  }
  config.sim.preset = preset;
  for (const auto& assignment : beneath) {
    applyOverride(assignment, config, locations, "the command's default " + assignment);
  }
  if (yaml) {
    const Source source{source_name, true};
    std::vector<YAML::Node> documents;
    try {
      documents = YAML::LoadAll(*yaml);
    } catch (const YAML::Exception& e) {
      fail(where(source, e.mark), "", "invalid YAML: " + e.msg);
    }
    if (documents.size() > 1) {
      fail(where(source, documents[1].Mark()), "",
           "a configuration file holds one YAML document, this is a second one");
    }
    if (!documents.empty()) {
      loadDocument(Context{source, locations, true}, documents.front(), config);
    }
  }
  for (const auto& assignment : overrides) {
    applyOverride(assignment, config, locations);
  }
  for (const std::string_view setting : presetSettings(preset)) {
    const std::string key(setting.substr(0, setting.find('=')));
    const auto it = locations.find(key);
    // A preset may set a key twice (a later layer refines an earlier one): name it once.
    if (it != locations.end() && it->second.rfind("sim.preset=", 0) != 0 &&
        std::find(config.preset_overridden.begin(), config.preset_overridden.end(), key) == config.preset_overridden.end())
      config.preset_overridden.push_back(key);
  }
  if (!relations) return config;
  try {
    checkRelations(config);
  } catch (const Violation& v) {
    throw ConfigError(locate(v, locations));
  }
  return config;
}

Config load(const std::optional<std::string>& yaml, const std::string& source_name,
            const std::vector<std::string>& overrides, const std::vector<std::string>& beneath) {
  // sim.preset is a layer beneath the file and the overrides, so that what they say wins
  // over it: a first reading finds which preset they ask for.
  Config asked = loadLayers(yaml, source_name, overrides, beneath, SimPreset::Ideal, false);
  return loadLayers(yaml, source_name, overrides, beneath, asked.sim.preset, true);
}

// ---------------------------------------------------------------------------
// Writing

/// Writes one struct as commented YAML at a given depth; a visitor of the schema.
class Writer {
 public:
  Writer(std::string& out, std::string prefix, std::size_t depth)
      : out_(out), prefix_(std::move(prefix)), depth_(depth), indent_(2 * depth, ' ') {}

  void value(std::string_view key, double& x, Range, std::string_view doc) { line(key, yamlDouble(x), doc); }
  void value(std::string_view key, int& x, Range, std::string_view doc) { line(key, std::to_string(x), doc); }
  void value(std::string_view key, bool& x, std::string_view doc) { line(key, x ? "true" : "false", doc); }
  void value(std::string_view key, std::string& x, std::string_view doc) { line(key, yamlString(x), doc); }

  template <std::size_t N>
  void value(std::string_view key, std::array<double, N>& xs, Range, std::string_view doc) {
    std::vector<std::string> items;
    items.reserve(N);
    for (const double x : xs) {
      items.push_back(yamlDouble(x));
    }
    line(key, "[" + join(items, ", ") + "]", doc);
  }

  void value(std::string_view key, std::vector<std::string>& xs, std::string_view doc) {
    std::vector<std::string> items;
    items.reserve(xs.size());
    for (const auto& x : xs) {
      items.push_back(yamlString(x));
    }
    line(key, "[" + join(items, ", ") + "]", doc);
  }

  template <class E, std::size_t N>
  void choice(std::string_view key, E& x, std::span<const Choice<E>, N> choices, std::string_view doc) {
    const auto found = std::find_if(choices.begin(), choices.end(), [&](const Choice<E>& c) { return c.value == x; });
    if (found == choices.end()) {
      throw ConfigError(joinPath(prefix_, key) + ": the value has no name in the schema, so cannot be written");
    }
    line(key, yamlString(std::string(found->name)), doc);
  }

  template <class S>
  void section(std::string_view key, S& s, std::string_view doc) {
    startElement();
    // A blank line sets a section off from what precedes it, except at the top
    // of its parent, where the parent's own line already does.
    if (depth_ == 0 || !first_) {
      out_ += "\n";
    }
    first_ = false;
    after_section_ = true;
    if (!doc.empty()) {
      out_ += indent_ + "# " + std::string(doc) + "\n";
    }
    out_ += indent_ + std::string(key) + ":\n";
    Writer child(out_, joinPath(prefix_, key), depth_ + 1);
    s.visit(child);
  }

  /// Set off and documented as a section; a block sequence of its elements' maps,
  /// each written as a section is, or [] when empty.
  template <class S>
  void list(std::string_view key, std::vector<S>& items, std::size_t, std::string_view doc) {
    startElement();
    if (depth_ == 0 || !first_) {
      out_ += "\n";
    }
    first_ = false;
    after_section_ = true;
    if (!doc.empty()) {
      out_ += indent_ + "# " + std::string(doc) + "\n";
    }
    if (items.empty()) {
      out_ += indent_ + std::string(key) + ": []\n";
      return;
    }
    out_ += indent_ + std::string(key) + ":\n";
    for (std::size_t i = 0; i < items.size(); ++i) {
      if (i > 0) {
        out_ += "\n";
      }
      // The element's keys sit two columns right of its "- ".
      Writer child(out_, elementPath(joinPath(prefix_, key), i), depth_ + 2);
      child.dash_ = true;
      items[i].visit(child);
      if (child.dash_) {
        out_ += child.dashIndent() + "{}\n";  // an element type without keys
      }
    }
  }

 private:
  /// The indent of a list element's "- ", two columns left of its keys.
  std::string dashIndent() const { return indent_.substr(0, indent_.size() - 2) + "- "; }

  /// When a section or list heads a list element: the element's "-" goes on a
  /// line of its own, above the section's doc comment.
  void startElement() {
    if (dash_) {
      std::string dash = dashIndent();
      dash.pop_back();
      out_ += dash + "\n";
      dash_ = false;
    }
  }

  void line(std::string_view key, const std::string& text, std::string_view doc) {
    // Without a blank line a key after a section would read as the section's last key.
    if (after_section_) {
      out_ += "\n";
      after_section_ = false;
    }
    first_ = false;
    out_ += (dash_ ? dashIndent() : indent_) + std::string(key) + ": " + text;
    dash_ = false;
    if (!doc.empty()) {
      out_ += "  # " + std::string(doc);
    }
    out_ += "\n";
  }

  std::string& out_;
  std::string prefix_;
  std::size_t depth_;
  std::string indent_;
  bool first_ = true;
  bool after_section_ = false;
  bool dash_ = false;  ///< The next line starts a list element, with its "- ".
};

std::string writeBody(Config config) {
  std::string out;
  Writer writer(out, "", 0);
  config.visit(writer);
  return out;
}

}  // namespace

Config loadConfig(const std::string& path, const std::vector<std::string>& overrides,
                  const std::vector<std::string>& beneath) {
  if (path.empty()) {
    return load(std::nullopt, "", overrides, beneath);
  }
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) {
    throw ConfigError(path + ": cannot read the configuration file: it does not exist");
  }
  if (std::filesystem::is_directory(status)) {
    throw ConfigError(path + ": cannot read the configuration file: it is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ConfigError(path + ": cannot open the configuration file for reading");
  }
  // A configuration is a few kilobytes: read at most kMaxConfigBytes, so that /dev/zero or
  // a wrong path to a recording is refused, not read until memory runs out.
  constexpr std::size_t kMaxConfigBytes = 4u << 20;
  std::string text;
  try {
    char chunk[65536];
    while (in && text.size() <= kMaxConfigBytes) {
      in.read(chunk, sizeof chunk);
      text.append(chunk, static_cast<std::size_t>(in.gcount()));
    }
  } catch (const std::exception& e) {  // libstdc++ throws from underflow on a read error (EIO)
    throw ConfigError(path + ": error while reading the configuration file: " + e.what());
  }
  if (in.bad()) {
    throw ConfigError(path + ": error while reading the configuration file");
  }
  // An empty file is a write cut short or the wrong file, not "the defaults" (those need no
  // --config): refuse it rather than run on settings nobody chose.
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw ConfigError(path + ": the configuration file is empty (for the built-in defaults, give no --config)");
  }
  if (text.size() > kMaxConfigBytes) {
    throw ConfigError(path + ": is larger than " + std::to_string(kMaxConfigBytes >> 20) +
                      " MiB, not a configuration (they are a few kB)");
  }
  return load(text, path, overrides, beneath);
}

Config loadConfigFromString(const std::string& yaml, const std::string& source_name,
                            const std::vector<std::string>& overrides, const std::vector<std::string>& beneath) {
  return load(yaml, source_name, overrides, beneath);
}

std::string writeConfigYaml(const Config& config) {
  const std::string body = writeBody(config);
  // Only the defaults may claim to be the defaults; anything else (an effective
  // configuration being shown) says what it is.
  const std::string header =
      body == writeBody(Config{})
          ? "# goalkeeper configuration: every key with its default value.\n"
            "# Written by `goalkeeper config defaults` from the struct defaults in include/gk/*/config.hpp;\n"
            "# regenerate it with `goalkeeper config defaults > config/default.yaml`, do not edit it.\n"
            "# A configuration file needs only the keys it changes: the others keep these defaults.\n"
          : "# goalkeeper configuration: every key with its value.\n"
            "# The defaults are written by `goalkeeper config defaults`.\n";
  return header + body;
}

void validate(const Config& config) {
  try {
    checkRelations(config);
  } catch (const Violation& v) {
    throw ConfigError(v.message);
  }
}

}  // namespace gk
