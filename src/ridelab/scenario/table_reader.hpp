#pragma once
// Internal to the scenario reader (scenario.cpp and the kind readers beside it): one TOML table
// read key by key. The reader remembers every key it asked for, in order; finish() rejects any
// other key of the table and lists the asked ones, so that a kind's reader is also the list of
// its keys and reads only those. Errors are ScenarioErrors at the key's line (or the table's).
//
// Each typed read may say what its key is (a Doc: description, unit, allowed range or choices).
// In describe mode (scenario_keys(), keys.hpp) a reader records every key it asks for as a
// KeyDoc: required keys do not fail, check() runs nothing and an absent sub-table reads as an
// empty one, so that running a kind's reader documents the kind.
#include <toml++/toml.h>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "ridelab/field_error.hpp"
#include "ridelab/scenario/keys.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "ridelab/text.hpp"

namespace ridelab::scenario::detail {

// Aliases of a FieldError's field: {field, key} pairs for a value the file may give under
// another key (a blend's `weight` sets weight_small and weight_large).
using Aliases = std::vector<std::pair<std::string, std::string>>;

/// "a, b or c" (`last` between the last two), for the lists of valid names in messages.
inline std::string listed(const std::vector<std::string>& names, const char* last = " or ") {
  std::string list;
  for (std::size_t i = 0; i < names.size(); ++i)
    list += (i == 0 ? "" : i + 1 == names.size() ? last : ", ") + names[i];
  return list;
}

/// The values a number may take. The bounds and `whole` are checked by a read whose Doc says
/// `enforce` (the message; the value follows as ", got V"); otherwise they document what a
/// domain check (a validate()) enforces. `note`: what the bounds cannot say ("below 1 / (2
/// n_max)"), documentation only.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  bool whole = false;
  const char* note = nullptr;

  bool bounded() const { return std::isfinite(lo) || std::isfinite(hi) || whole; }
  /// Finite, within the bounds, whole if `whole`.
  bool contains(double v) const {
    if (!std::isfinite(v)) return false;
    if (lo_open ? !(v > lo) : !(v >= lo)) return false;
    if (hi_open ? !(v < hi) : !(v <= hi)) return false;
    return !whole || v == std::floor(v);
  }
  std::string text() const {
    const auto num = [&](double v) {
      if (whole && std::fabs(v) < 1e16) return std::to_string(static_cast<long long>(v));
      return shown_number(v);
    };
    std::string t;
    if (std::isfinite(lo) && std::isfinite(hi))
      t = std::string(lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]");
    else if (std::isfinite(lo))
      t = std::string(lo_open ? "> " : ">= ") + num(lo);
    else if (std::isfinite(hi))
      t = std::string(hi_open ? "< " : "<= ") + num(hi);
    if (whole) t = t.empty() ? "whole" : "whole, " + t;
    if (note) t += (t.empty() ? "" : "; ") + std::string(note);
    return t;
  }
};
inline Range above(double lo) {
  return {lo, std::numeric_limits<double>::infinity(), true};
}
inline Range at_least(double lo) {
  return {lo, std::numeric_limits<double>::infinity()};
}
inline Range within(double lo, double hi) {
  return {lo, hi};
}
inline Range whole_within(double lo, double hi) {
  return {lo, hi, false, false, true};
}
inline Range noted(const char* note) {
  Range r;
  r.note = note;
  return r;
}
inline Range noted(Range r, const char* note) {
  r.note = note;
  return r;
}

/// What a read says about its key, for the key listing (and, with `enforce`, its range check).
struct Doc {
  const char* what = "";  // one line
  /// nullptr: from the key's suffix (key_unit()); "" for none.
  const char* unit = nullptr;
  std::optional<Range> range = std::nullopt;
  /// The values a string may take (documentation: the reader checks them with its own message).
  std::vector<std::string> choices = {};
  /// Set: the read refuses a given value outside `range` with this message (", got V" after).
  const char* enforce = nullptr;
  /// Shown instead of the fallback ("the file's stem").
  const char* shown_default = nullptr;
  /// Optional in general, required in this case ("mounting = \"series_spring\"").
  const char* required_when = nullptr;
};

/// The unit a key's name ends in (`_m`, `_N_per_m`, `_s`, `_hz`, ...), "" for none.
inline std::string key_unit(const std::string& key) {
  static const std::pair<const char*, const char*> kSuffixes[] = {{"_N_s_per_m_V", "N s/(m V)"},
                                                                  {"_N_per_m_V", "N/(m V)"},
                                                                  {"_N_s_per_m", "N s/m"},
                                                                  {"_N_per_m", "N/m"},
                                                                  {"_N_per_s", "N/s"},
                                                                  {"_m_per_s", "m/s"},
                                                                  {"_per_m2", "1/m^2"},
                                                                  {"_per_s", "1/s"},
                                                                  {"_kg_m2", "kg m^2"},
                                                                  {"_m_s2", "m/s^2"},
                                                                  {"_m_s", "m/s"},
                                                                  {"_km_h", "km/h"},
                                                                  {"_kg", "kg"},
                                                                  {"_hz", "Hz"},
                                                                  {"_rad", "rad"},
                                                                  {"_s", "s"},
                                                                  {"_m", "m"},
                                                                  {"_N", "N"},
                                                                  {"_V", "V"},
                                                                  {"_A", "A"},
                                                                  {"_F", "F"},
                                                                  {"_g", "g"}};
  for (const auto& [suffix, unit] : kSuffixes) {
    const std::string sfx(suffix);
    if (key.size() > sfx.size() && key.compare(key.size() - sfx.size(), sfx.size(), sfx) == 0)
      return unit;
  }
  return "";
}

/// Where a describing reader puts what it learns: shared by a reader and its sub-readers.
struct Describe {
  std::vector<KeyDoc> keys;
  std::string kind, kind_key;  // the kind being described ("" = the table's common keys)
};

class TableReader {
 public:
  /// `path`: the table's dotted name ("vehicle.front", "controllers[1]"; "" = the file's top);
  /// `file`: the scenario file, for messages.
  TableReader(const toml::table& t, std::string path, std::string file)
      : t_(t), path_(std::move(path)), file_(std::move(file)) {}
  /// A reader in describe mode: `t` is read as usual (a kind's selecting key), and every key
  /// asked for is recorded into `d`.
  TableReader(const toml::table& t, std::string path, Describe& d)
      : t_(t), path_(std::move(path)), file_("(describe)"), describe_(&d) {}

  /// In describe mode: documenting the keys, not reading a file. A reader that reads a key
  /// only in some cases reads it here too.
  bool describing() const noexcept { return describe_ != nullptr; }
  /// A reader of `t`, the sub-table `key` of this one (describe mode carried over).
  TableReader child(const toml::table& t, const std::string& key) const {
    TableReader r(t, qualified(key), file_);
    r.describe_ = describe_;
    return r;
  }

  const std::string& file() const noexcept { return file_; }
  const toml::table& table() const noexcept { return t_; }

  // At the key's line, else (absent key, "" = the table itself) at the table's line.
  [[noreturn]] void fail(const toml::node* n, const std::string& key,
                         const std::string& msg) const {
    const bool overridden = n && n->source().begin.line == 0;  // an override's value has no line
    const std::size_t line = n ? n->source().begin.line : t_.source().begin.line;
    throw ScenarioError(file_, line, qualified(key), msg, overridden);
  }
  /// A dotted key ("front.wheel_mass_kg", from a FieldError) points at the deepest table on
  /// its path that exists.
  [[noreturn]] void fail(const std::string& key, const std::string& msg) const {
    fail(key.empty() ? nullptr : deepest(key), key, msg);
  }
  std::string qualified(const std::string& key) const {
    if (key.empty()) return path_;
    return path_.empty() ? key : path_ + "." + key;
  }
  /// The key's node (nullptr when absent); the key counts as read. In describe mode the key
  /// is recorded (undocumented until a typed read, or `doc` with `type`, documents it).
  const toml::node* node(const std::string& key) {
    if (seen_.insert(key).second) {
      asked_.push_back(key);
      if (describe_) {
        KeyDoc k;
        k.table = path_;
        k.kind = describe_->kind;
        k.kind_key = describe_->kind_key;
        k.key = key;
        describe_->keys.push_back(std::move(k));
      }
    }
    return t_.get(key);
  }
  /// The same, documenting the key as a value of `type` (a table of exponents, ...).
  const toml::node* node(const std::string& key, const char* type, const Doc& doc,
                         const std::string& shown = "") {
    const toml::node* n = node(key);
    record(key, type, shown, doc, false);
    return n;
  }
  bool has(const std::string& key) const { return t_.contains(key); }

  double number(const std::string& key, double fallback, const Doc& doc = {}) {
    const toml::node* n = node(key);
    record(key, doc.range && doc.range->whole ? "integer" : "number", shown_number(fallback), doc,
           false);
    if (!n) return fallback;
    if (auto v = n->value<double>(); v && (n->is_floating_point() || n->is_integer())) {
      if (doc.enforce && doc.range && !doc.range->contains(*v))
        fail(n, key, std::string(doc.enforce) + ", got " + shown_number(*v));
      return *v;
    }
    fail(n, key, "expected a number");
  }
  double required_number(const std::string& key, const std::string& why = "is required",
                         const Doc& doc = {}) {
    if (describe_ || !has(key)) {  // described as required even when given (a kind's key)
      node(key);
      record(key, doc.range && doc.range->whole ? "integer" : "number", "", doc, true);
      if (!has(key)) {
        if (describe_) return 0;
        fail(nullptr, key, why);
      }
    }
    return number(key, 0, doc);
  }
  double required_number(const std::string& key, const Doc& doc) {
    return required_number(key, "is required", doc);
  }
  double positive(const std::string& key, double fallback, Doc doc = {}) {
    if (!doc.range) doc.range = above(0);
    const double v = number(key, fallback, doc);
    if (!(v > 0) || !std::isfinite(v))
      fail(key, "expected a positive number, got " + shown_number(v));
    return v;
  }
  std::string string(const std::string& key, const std::string& fallback, const Doc& doc = {}) {
    const toml::node* n = node(key);
    record(key, "string", quoted(fallback), doc, false);
    if (!n) return fallback;
    if (!n->is_string()) fail(n, key, "expected a string");
    return n->value<std::string>().value();
  }
  std::string required_string(const std::string& key, const Doc& doc = {}) {
    if (describe_ || !has(key)) {  // described as required even when given (a kind's key)
      node(key);
      record(key, "string", "", doc, true);
      if (!has(key)) {
        if (describe_) return "";
        fail(nullptr, key, "is required");
      }
    }
    return string(key, "", doc);
  }
  bool boolean(const std::string& key, bool fallback, const Doc& doc = {}) {
    const toml::node* n = node(key);
    record(key, "boolean", fallback ? "true" : "false", doc, false);
    if (!n) return fallback;
    if (!n->is_boolean()) fail(n, key, "expected true or false");
    return n->value<bool>().value();
  }
  std::vector<double> numbers(const std::string& key, std::vector<double> fallback,
                              const Doc& doc = {}) {
    const toml::node* n = node(key);
    std::string shown = "[";
    for (std::size_t i = 0; i < fallback.size(); ++i)
      shown += (i ? ", " : "") + shown_number(fallback[i]);
    record(key, "number[]", shown + "]", doc, false);
    if (!n) return fallback;
    const toml::array* a = n->as_array();
    if (!a) fail(n, key, "expected an array of numbers");
    std::vector<double> out;
    for (const auto& e : *a) {
      auto v = e.value<double>();
      if (!v) fail(&e, key, "expected an array of numbers");
      out.push_back(*v);
    }
    return out;
  }
  std::vector<std::string> strings(const std::string& key, std::vector<std::string> fallback,
                                   const Doc& doc = {}) {
    const toml::node* n = node(key);
    std::string shown = "[";
    for (std::size_t i = 0; i < fallback.size(); ++i)
      shown += (i ? ", " : "") + quoted(fallback[i]);
    record(key, "string[]", shown + "]", doc, false);
    if (!n) return fallback;
    const toml::array* a = n->as_array();
    if (!a) fail(n, key, "expected an array of strings");
    std::vector<std::string> out;
    for (const auto& e : *a) {
      if (!e.is_string()) fail(&e, key, "expected an array of strings");
      out.push_back(e.value<std::string>().value());
    }
    return out;
  }
  /// A sub-table [path.key]: nullptr when absent, an error when `key` is not a table. In
  /// describe mode an absent one is an empty table, so that its reader documents its keys.
  const toml::table* sub_table(const std::string& key, const Doc& doc = {}, bool required = false) {
    const toml::node* n = node(key);
    record(key, "table", "", doc, required);
    if (!n) return describe_ ? &empty_table() : nullptr;
    if (!n->is_table()) fail(n, key, "expected a table [" + qualified(key) + "]");
    return n->as_table();
  }
  /// A reader of the sub-table [path.key] (`empty` when absent, at this table's line).
  TableReader sub_reader(const std::string& key, const toml::table& empty, const Doc& doc = {}) {
    const toml::table* t = sub_table(key, doc);
    return child(t ? *t : empty, key);
  }

  // Runs a domain check (a validate(), a constructor). A FieldError becomes a ScenarioError at
  // the key it names (through `aliases` when the file gave the value under another key); any
  // other std::invalid_argument at `key` ("" = the table). In describe mode it runs nothing
  // and gives a value-initialised result.
  template <class F>
  auto check(F&& f, const std::string& key = "", const Aliases& aliases = {}) {
    using Result = decltype(f());
    if (describe_) {
      if constexpr (std::is_void_v<Result>)
        return;
      else
        return Result{};
    }
    try {
      return f();
    } catch (const FieldError& e) {
      fail(key_of(e.field(), aliases), e.message());
    } catch (const std::invalid_argument& e) {
      fail(key, e.what());
    }
  }
  std::string key_of(const std::string& field, const Aliases& aliases) const {
    for (const auto& [from, to] : aliases)
      if (from == field && has(to)) return to;
    return field;
  }
  /// Keys of this table that apply only in another case (`when`: "measure = \"estimated\""),
  /// not read in this one: finish() refuses them with that, not as unknown keys.
  void only_when(const std::vector<std::string>& keys, const std::string& when) {
    for (const auto& key : keys)
      only_when_.emplace_back(key, when);
  }
  /// Every key of the table must have been read; the message lists the keys that were.
  void finish() const { finish(asked_); }
  /// The same with the list of valid keys given.
  void finish(const std::vector<std::string>& allowed) const {
    for (const auto& [k, v] : t_) {
      const std::string key(k.str());
      if (seen_.count(key)) continue;
      for (const auto& [conditional, when] : only_when_)
        if (conditional == key) fail(&v, key, "applies only with " + when);
      std::string list;
      for (const auto& a : allowed)
        list += (list.empty() ? "" : ", ") + a;
      fail(&v, key, "unknown key; expected one of " + list);
    }
  }

 private:
  static const toml::table& empty_table() {
    static const toml::table empty;
    return empty;
  }
  static std::string quoted(const std::string& s) { return "\"" + s + "\""; }
  // Describe mode: the key's documentation, filled in by its first typed read.
  void record(const std::string& key, const char* type, const std::string& shown, const Doc& doc,
              bool required) {
    if (!describe_) return;
    for (KeyDoc& k : describe_->keys) {
      if (k.table != path_ || k.key != key || k.kind != describe_->kind || !k.type.empty())
        continue;
      k.type = type;
      k.unit = doc.unit ? doc.unit : key_unit(key);
      k.required = required;
      k.default_value = required ? "" : doc.shown_default ? doc.shown_default : shown;
      if (doc.range) {
        k.min = doc.range->lo, k.max = doc.range->hi;
        k.min_open = doc.range->lo_open, k.max_open = doc.range->hi_open;
        k.whole = doc.range->whole;
      }
      if (doc.range && doc.range->bounded())
        k.range = doc.range->text();
      else if (doc.range && doc.range->note)
        k.range = doc.range->note;
      if (!doc.choices.empty()) {
        k.range = "one of ";
        for (std::size_t i = 0; i < doc.choices.size(); ++i)
          k.range += (i ? ", " : "") + quoted(doc.choices[i]);
      }
      if (doc.required_when) k.required_when = doc.required_when;
      k.description = doc.what;
      return;
    }
  }

  const toml::node* deepest(const std::string& key) const {
    const toml::node* found = nullptr;
    const toml::table* t = &t_;
    for (std::size_t b = 0; t;) {
      const std::size_t e = key.find('.', b);
      const toml::node* n = t->get(key.substr(b, e == std::string::npos ? e : e - b));
      if (!n) break;
      found = n;
      if (e == std::string::npos) break;
      t = n->as_table();
      b = e + 1;
    }
    return found;
  }

  const toml::table& t_;
  std::string path_, file_;
  std::set<std::string> seen_;
  std::vector<std::string> asked_;
  std::vector<std::pair<std::string, std::string>> only_when_;  // key, the case it applies in
  Describe* describe_ = nullptr;
};

}  // namespace ridelab::scenario::detail
