#include "core/params.h"

#include <charconv>
#include <cmath>
#include <sstream>

#include "core/error.h"

namespace cipg {
namespace {

std::string format_range(const Range& r, bool integer) {
  auto bound = [integer](double v) {
    if (std::isinf(v)) return std::string(v < 0 ? "-inf" : "inf");
    if (integer && v == 1.8446744073709552e19) return std::string("18446744073709551615");  // 2^64 - 1
    return integer && std::fabs(v) < 9e18 ? std::to_string(static_cast<long long>(v)) : format_double(v);
  };
  return "[" + bound(r.min) + ", " + bound(r.max) + "]";
}

[[noreturn]] void reject(std::string_view context, std::string_view name, std::string_view value,
                         const ParamSpec& spec) {
  throw InputError(std::string(context) + ": parameter '" + std::string(name) + "' = '" +
                   std::string(value) + "' is invalid; expected " + spec.valid_values());
}

}  // namespace

std::string join_names(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) out += (i ? separator : "") + items[i];
  return out;
}

std::string format_double(double x) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

bool parse_double(std::string_view text, double& out) {
  while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
  while (!text.empty() && text.back() == ' ') text.remove_suffix(1);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return false;
  double value = 0;
  auto res = std::from_chars(text.data(), text.data() + text.size(), value);
  if (res.ec != std::errc() || res.ptr != text.data() + text.size() || !std::isfinite(value)) return false;
  out = value;
  return true;
}

bool parse_double_list(std::string_view text, std::vector<double>& out) {
  out.clear();
  if (text.empty()) return false;
  size_t start = 0;
  while (true) {
    size_t comma = text.find(',', start);
    double value = 0;
    if (!parse_double(text.substr(start, comma == std::string_view::npos ? text.npos : comma - start), value))
      return false;
    out.push_back(value);
    if (comma == std::string_view::npos) return true;
    start = comma + 1;
  }
}

std::string ParamSpec::valid_values() const {
  switch (kind) {
    case Kind::kReal:
      return "a finite number in " + format_range(range, false) + (unit.empty() ? "" : " (" + unit + ")");
    case Kind::kInteger:
      return "an integer in " + format_range(range, true);
    case Kind::kBoolean:
      return "true or false";
    case Kind::kChoice:
      return "one of: " + join_names(choices);
  }
  return "";
}

void ParamList::real(std::string name, double& field, std::string unit, std::string doc, Range range) {
  ParamSpec spec{name, ParamSpec::Kind::kReal, std::move(unit), std::move(doc), range, {}, format_double(field)};
  entries_.push_back({spec, [&field] { return format_double(field); },
                      [&field, spec](std::string_view value, std::string_view context) {
                        double v = 0;
                        if (!parse_double(value, v) || v < spec.range.min || v > spec.range.max)
                          reject(context, spec.name, value, spec);
                        field = v;
                      }});
}

void ParamList::integer(std::string name, int& field, std::string unit, std::string doc, Range range) {
  ParamSpec spec{name, ParamSpec::Kind::kInteger, std::move(unit), std::move(doc), range, {},
                 std::to_string(field)};
  entries_.push_back({spec, [&field] { return std::to_string(field); },
                      [&field, spec](std::string_view value, std::string_view context) {
                        double v = 0;
                        if (!parse_double(value, v) || v != std::floor(v) || v < spec.range.min ||
                            v > spec.range.max || std::fabs(v) > 2e9)
                          reject(context, spec.name, value, spec);
                        field = static_cast<int>(v);
                      }});
}

void ParamList::unsigned64(std::string name, unsigned long long& field, std::string doc) {
  ParamSpec spec{name, ParamSpec::Kind::kInteger, "", std::move(doc), {0, 1.8446744073709552e19}, {},
                 std::to_string(field), true};
  entries_.push_back({spec, [&field] { return std::to_string(field); },
                      [&field, spec](std::string_view value, std::string_view context) {
                        unsigned long long v = 0;
                        auto res = std::from_chars(value.data(), value.data() + value.size(), v);
                        if (value.empty() || res.ec != std::errc() || res.ptr != value.data() + value.size())
                          reject(context, spec.name, value, spec);
                        field = v;
                      }});
}

void ParamList::boolean(std::string name, bool& field, std::string doc) {
  ParamSpec spec{name, ParamSpec::Kind::kBoolean, "", std::move(doc), {}, {}, field ? "true" : "false"};
  entries_.push_back({spec, [&field] { return std::string(field ? "true" : "false"); },
                      [&field, spec](std::string_view value, std::string_view context) {
                        if (value == "true" || value == "on" || value == "yes" || value == "1") {
                          field = true;
                        } else if (value == "false" || value == "off" || value == "no" || value == "0") {
                          field = false;
                        } else {
                          reject(context, spec.name, value, spec);
                        }
                      }});
}

void ParamList::choice(std::string name, std::string& field, std::vector<std::string> choices, std::string doc) {
  ParamSpec spec{name, ParamSpec::Kind::kChoice, "", std::move(doc), {}, std::move(choices), field};
  entries_.push_back({spec, [&field] { return field; },
                      [&field, spec](std::string_view value, std::string_view context) {
                        for (const auto& c : spec.choices) {
                          if (c == value) {
                            field = c;
                            return;
                          }
                        }
                        reject(context, spec.name, value, spec);
                      }});
}

void ParamList::add_choice(std::string name, std::vector<std::string> names, std::string doc,
                           std::function<int()> get, std::function<void(int)> set) {
  ParamSpec spec{name, ParamSpec::Kind::kChoice, "", std::move(doc), {}, std::move(names), {}};
  spec.default_text = spec.choices.at(static_cast<size_t>(get()));
  auto choices = spec.choices;
  entries_.push_back({spec, [get, choices] { return choices.at(static_cast<size_t>(get())); },
                      [set, spec](std::string_view value, std::string_view context) {
                        for (size_t i = 0; i < spec.choices.size(); ++i) {
                          if (spec.choices[i] == value) {
                            set(static_cast<int>(i));
                            return;
                          }
                        }
                        reject(context, spec.name, value, spec);
                      }});
}

std::vector<ParamSpec> ParamList::specs() const {
  std::vector<ParamSpec> out;
  for (const auto& e : entries_) out.push_back(e.spec);
  return out;
}

const ParamList::Entry* ParamList::find(std::string_view name) const {
  for (const auto& e : entries_)
    if (e.spec.name == name) return &e;
  return nullptr;
}

bool ParamList::has(std::string_view name) const { return find(name) != nullptr; }

std::string ParamList::get(std::string_view name) const {
  const Entry* e = find(name);
  if (!e) throw std::logic_error("ParamList::get: no parameter " + std::string(name));
  return e->get();
}

void ParamList::set(std::string_view name, std::string_view value, std::string_view context) {
  const Entry* e = find(name);
  if (!e)
    throw InputError(std::string(context) + ": unknown parameter '" + std::string(name) +
                     "'; valid parameters: " + names());
  e->set(value, context);
}

void ParamList::apply(const ParamMap& values, std::string_view context) {
  for (const auto& [name, value] : values) set(name, value, context);
}

ParamMap ParamList::values() const {
  ParamMap out;
  for (const auto& e : entries_) out[e.spec.name] = e.get();
  return out;
}

std::vector<std::pair<std::string, std::string>> ParamList::ordered_values() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& e : entries_) out.emplace_back(e.spec.name, e.get());
  return out;
}

std::string ParamList::names() const {
  std::vector<std::string> n;
  for (const auto& e : entries_) n.push_back(e.spec.name);
  return n.empty() ? std::string("(none)") : join_names(n);
}

}  // namespace cipg
