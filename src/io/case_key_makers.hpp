// Makers of case-key declarations (io/case_keys.hpp): one call per key gives its docs (type, unit,
// default, range) and its reading and writing, from one default and one range.
#pragma once
#include <charconv>
#include <cmath>
#include <optional>

#include "io/case_keys.hpp"

namespace sedsph::case_keys::make {

inline std::string format(double v) {
  if (v == HUGE_VAL) return "∞";
  if (v == std::floor(v) && std::fabs(v) < 1e6) return std::to_string(static_cast<long long>(v));
  char buf[40];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  std::string s(buf, end);
  const auto e = s.find('e');  // 1e+09 -> 1e9, 1e-06 -> 1e-6
  if (e != std::string::npos) {
    std::string exp = s.substr(e + 1);
    const bool neg = exp[0] == '-';
    exp = exp.substr(exp[0] == '-' || exp[0] == '+' ? 1 : 0);
    while (exp.size() > 1 && exp[0] == '0') exp.erase(0, 1);
    s = s.substr(0, e + 1) + (neg ? "-" : "") + exp;
  }
  return s;
}

inline std::string format(const Vec& v) {
  std::string s = "[";
  for (int k = 0; k < kDim; ++k) s += (k ? ", " : "") + format(v[k]);
  return s + "]";
}

inline toml::array to_array(const Vec& v) {
  toml::array a;
  for (int k = 0; k < kDim; ++k) a.push_back(v[k]);
  return a;
}

struct Range {
  double lo = -HUGE_VAL, hi = HUGE_VAL;
  bool lo_open = false;
  std::string doc() const {
    if (lo == -HUGE_VAL && hi == HUGE_VAL) return "";
    // (appended, not concatenated to a literal: GCC 12 warns falsely on the latter, -Wrestrict)
    std::string s = hi == HUGE_VAL ? (lo_open ? "> " : ">= ") : (lo_open ? "(" : "[");
    s.append(format(lo));
    if (hi != HUGE_VAL) s.append(", ").append(format(hi)).append("]");
    return s;
  }
};

// A default computed from the keys read before (the docs say it in words).
template <class S, class T>
struct Derived {
  std::string doc;
  std::function<T(const S&, const Config&)> value;
};

template <class S>
Key<S> number(std::string name, double S::*m, std::string unit, std::optional<double> def,
              Range range, std::string doc, Derived<S, double> derived = {}) {
  Key<S> k{name, "number", unit, "", range.doc(), std::move(doc), {}, {}, {}, {}};
  k.default_doc = derived.value ? derived.doc : def ? format(*def) : "**required**";
  k.read = [=](S& s, Reader& r, const Config& c) {
    s.*m = r.number(name, derived.value ? derived.value(s, c) : def, range.lo, range.hi,
                    range.lo_open);
  };
  k.write = [=](const S& s, toml::table& t) {
    if (std::isfinite(s.*m)) t.insert(name, s.*m);  // an absent optional value stays absent
  };
  return k;
}

// A number that may be absent (its member then holds `absent`, e.g. NaN or infinity).
template <class S>
Key<S> optional_number(std::string name, double S::*m, std::string unit, double absent,
                       std::string absent_doc, Range range, std::string doc) {
  Key<S> k{name, "number", unit, std::move(absent_doc), range.doc(), std::move(doc), {},
           {},   {},       {}};
  k.read = [=](S& s, Reader& r, const Config&) {
    s.*m = r.has(name) ? r.number(name, 0.0, range.lo, range.hi, range.lo_open) : absent;
  };
  k.write = [=](const S& s, toml::table& t) {
    if (std::isfinite(s.*m)) t.insert(name, s.*m);
  };
  return k;
}

template <class S, class I>
Key<S> integer(std::string name, I S::*m, long long def, long long lo, long long hi,
               std::string doc) {
  std::string range = "[";  // (appended: see Range::doc)
  range.append(std::to_string(lo)).append(", ").append(std::to_string(hi)).append("]");
  Key<S> k{name, "integer", "–", std::to_string(def), range, std::move(doc), {}, {}, {}, {}};
  k.read = [=](S& s, Reader& r, const Config&) {
    s.*m = static_cast<I>(r.integer(name, def, lo, hi));
  };
  k.write = [=](const S& s, toml::table& t) { t.insert(name, static_cast<long long>(s.*m)); };
  return k;
}

template <class S>
Key<S> boolean(std::string name, bool S::*m, bool def, std::string doc,
               Derived<S, bool> derived = {}) {
  Key<S> k{name, "bool",
           "–",  derived.value ? derived.doc : def ? "true" : "false",
           "",   std::move(doc),
           {},   {},
           {},   {}};
  k.read = [=](S& s, Reader& r, const Config& c) {
    s.*m = r.boolean(name, derived.value ? derived.value(s, c) : def);
  };
  k.write = [=](const S& s, toml::table& t) { t.insert(name, s.*m); };
  return k;
}

template <class S>
Key<S> string(std::string name, std::string S::*m, std::optional<std::string> def,
              std::string doc) {
  Key<S> k{name, "string", "–", def ? "\"" + *def + "\"" : "**required**", "", std::move(doc), {},
           {},   {},       {}};
  k.read = [=](S& s, Reader& r, const Config&) { s.*m = r.string(name, def); };
  k.write = [=](const S& s, toml::table& t) { t.insert(name, s.*m); };
  return k;
}

template <class S, class E>
Key<S> choice(std::string name, E S::*m, const Names<E>& names, E def, std::string doc,
              std::string derived_doc = "") {
  std::string range;
  for (const auto& [s, e] : names) range += (range.empty() ? "\"" : ", \"") + s + "\"";
  Key<S> k{name,  "choice",
           "–",   derived_doc.empty() ? "\"" + name_of(names, def) + "\"" : derived_doc,
           range, std::move(doc),
           {},    {},
           {},    {}};
  k.read = [=, &names](S& s, Reader& r, const Config&) { s.*m = r.choice<E>(name, def, names); };
  k.write = [=, &names](const S& s, toml::table& t) { t.insert(name, name_of(names, s.*m)); };
  return k;
}

template <class S>
Key<S> vec(std::string name, Vec S::*m, std::string unit, std::optional<Vec> def, std::string doc) {
  Key<S> k{name, "[x, z]", unit, def ? format(*def) : "**required**", "", std::move(doc), {},
           {},   {},       {}};
  k.read = [=](S& s, Reader& r, const Config&) { s.*m = r.vec(name, def); };
  k.write = [=](const S& s, toml::table& t) { t.insert(name, to_array(s.*m)); };
  return k;
}

template <class S>
Key<S> only_if(Key<S> k, std::function<bool(const S&)> applies, std::string applies_doc) {
  k.applies = std::move(applies);
  k.applies_doc = std::move(applies_doc);
  return k;
}

template <class S>
inline Table<S> plain(std::string name, bool required, std::string title) {
  Table<S> t;
  t.name = std::move(name);
  t.required = required;
  t.title = std::move(title);
  return t;
}

template <class S>
inline Table<S> array(std::string name, bool required, std::string title) {
  Table<S> t = plain<S>(std::move(name), required, std::move(title));
  t.array = true;
  return t;
}

}  // namespace sedsph::case_keys::make
