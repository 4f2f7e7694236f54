#pragma once
// Internal to experiments/ (run_records.cc, policy_file.cc): the JSON form of a parameter matrix
// and of a policy's data, and the file name of run N, shared by the per-run records and the
// policy files.

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "algorithms/policy_kind.h"

namespace cipg::result_json {

/// "run_007.json": the name of run `run`'s record (runs/) and policy (policies/).
inline std::string run_file_name(int run) {
  std::ostringstream name;
  name << "run_" << std::setw(3) << std::setfill('0') << run << ".json";
  return name.str();
}

/// Deepest JSON nesting cipg reads: its policy files and run records nest 4 levels.
inline constexpr int kMaxNesting = 64;

/// Empty if `text` nests arrays and objects at most kMaxNesting deep, else what is wrong
/// ("nested deeper than 64 levels (line N)"). A cheap pre-scan that skips strings: nlohmann's
/// parser is iterative but destroying a deep value recurses once per level.
inline std::string nesting_error(const std::string& text) {
  int depth = 0;
  size_t line = 1;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
    } else if (c == '"') {
      for (++i; i < text.size() && text[i] != '"'; ++i)
        if (text[i] == '\\') ++i;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxNesting)
        return "nested deeper than " + std::to_string(kMaxNesting) + " levels (line " + std::to_string(line) + ")";
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return "";
}

/// The integer `j[key]` if it is a JSON integer in [lo, hi]; throws std::runtime_error naming the
/// key and the range otherwise (nlohmann's get<int>() wraps 2^40 and truncates 1.5 silently).
inline int bounded_int(const nlohmann::json& j, const char* key, int lo, int hi) {
  const nlohmann::json& v = j.at(key);
  if (v.is_number_unsigned() && v.get<unsigned long long>() <= static_cast<unsigned long long>(hi) &&
      static_cast<long long>(v.get<unsigned long long>()) >= lo)
    return static_cast<int>(v.get<unsigned long long>());
  if (v.is_number_integer() && !v.is_number_unsigned() && v.get<long long>() >= lo && v.get<long long>() <= hi)
    return static_cast<int>(v.get<long long>());
  throw std::runtime_error(std::string(key) + " = " + v.dump() + " is not an integer in [" + std::to_string(lo) + ", " +
                           std::to_string(hi) + "]");
}

/// A matrix as {"rows", "cols", "column_major": [...]}.
inline nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
  nlohmann::json data = nlohmann::json::array();
  for (Eigen::Index c = 0; c < m.cols(); ++c)
    for (Eigen::Index r = 0; r < m.rows(); ++r) data.push_back(m(r, c));
  return {{"rows", m.rows()}, {"cols", m.cols()}, {"column_major", data}};
}

/// The matrix of matrix_json; throws std::runtime_error (or a json exception) if it is inconsistent
/// or holds a non-finite entry.
inline Eigen::MatrixXd matrix_from(const nlohmann::json& j) {
  const auto rows = j.at("rows").get<Eigen::Index>(), cols = j.at("cols").get<Eigen::Index>();
  const auto& data = j.at("column_major");
  if (rows < 0 || cols < 0 || rows > 100000 || cols > 1000 || static_cast<Eigen::Index>(data.size()) != rows * cols)
    throw std::runtime_error("matrix has inconsistent dimensions");
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < rows * cols; ++i) {
    m(i % rows, i / rows) = data.at(static_cast<size_t>(i)).get<double>();
    if (!std::isfinite(m(i % rows, i / rows))) throw std::runtime_error("matrix has a non-finite entry");
  }
  return m;
}

/// A policy's data as {"kind", "settings": {name: text}, "arrays": [{"name", "rows", "cols",
/// "column_major"}]} (arrays in the kind's order).
inline nlohmann::json policy_json(const PolicyData& p) {
  nlohmann::json arrays = nlohmann::json::array();
  for (const auto& [name, a] : p.arrays) {
    nlohmann::json j = matrix_json(a);
    j["name"] = name;
    arrays.push_back(std::move(j));
  }
  return {{"kind", p.kind}, {"settings", p.settings}, {"arrays", arrays}};
}

/// The data of policy_json; throws std::runtime_error (or a json exception) if it is malformed.
inline PolicyData policy_from(const nlohmann::json& j) {
  PolicyData p;
  p.kind = j.at("kind").get<std::string>();
  if (p.kind.empty()) throw std::runtime_error("policy has an empty kind");
  for (const auto& [k, v] : j.at("settings").items()) p.settings[k] = v.get<std::string>();
  const auto& arrays = j.at("arrays");
  if (!arrays.is_array() || arrays.size() > 64) throw std::runtime_error("policy arrays must be a list of at most 64");
  for (const auto& a : arrays) p.arrays.emplace_back(a.at("name").get<std::string>(), matrix_from(a));
  return p;
}

}  // namespace cipg::result_json
