#include "solspace/core/toml_reader.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

namespace solspace {

std::string toml_where(const std::string& file, const toml::node& node) {
  const auto& src = node.source();
  if (src.begin.line == 0) return file;
  return fmt::format("{}:{}:{}", file, src.begin.line, src.begin.column);
}

std::string_view toml_type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "nothing";
  }
}

namespace {
toml::table parse_or_throw(std::string_view text, const std::string& name) {
  try {
    return toml::parse(text, std::string_view(name));
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(fmt::format("{}:{}:{}: TOML syntax error: {}", name, b.line, b.column, e.description()));
  }
}
}  // namespace

toml::table parse_toml_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the file", path));
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_or_throw(ss.str(), path);
}

toml::table parse_toml_string(std::string_view text, const std::string& name) { return parse_or_throw(text, name); }

TomlReader::TomlReader(const toml::table& table, std::string file, std::string context)
    : table_(table), file_(std::move(file)), context_(std::move(context)) {}

std::string TomlReader::where() const { return fmt::format("{}: {}", toml_where(file_, table_), context_); }

std::string TomlReader::where(std::string_view key) const {
  const toml::node* n = table_.get(key);
  return fmt::format("{}: {}.{}", toml_where(file_, n ? *n : static_cast<const toml::node&>(table_)), context_, key);
}

void TomlReader::fail(std::string_view key, const std::string& message) const {
  throw InputError(fmt::format("{}: {}", where(key), message));
}

void TomlReader::fail_at(const toml::node& node, const std::string& message) const {
  throw InputError(fmt::format("{}: {}: {}", toml_where(file_, node), context_, message));
}

std::string TomlReader::string(std::string_view key) const {
  auto v = optional_string(key);
  if (!v) fail(key, "is required (a string)");
  return *v;
}

std::optional<std::string> TomlReader::optional_string(std::string_view key) const {
  const toml::node* n = table_.get(key);
  if (!n) return std::nullopt;
  if (auto s = n->value<std::string>(); s && n->is_string()) return *s;
  fail(key, fmt::format("expected a string, found {}", toml_type_name(*n)));
}

std::string TomlReader::string_or(std::string_view key, std::string fallback) const {
  auto v = optional_string(key);
  return v ? *v : std::move(fallback);
}

double TomlReader::number(std::string_view key) const {
  auto v = optional_number(key);
  if (!v) fail(key, "is required (a number)");
  return *v;
}

std::optional<double> TomlReader::optional_number(std::string_view key) const {
  const toml::node* n = table_.get(key);
  if (!n) return std::nullopt;
  if (n->is_floating_point()) return n->as_floating_point()->get();
  if (n->is_integer()) return static_cast<double>(n->as_integer()->get());
  fail(key, fmt::format("expected a number, found {}", toml_type_name(*n)));
}

double TomlReader::number_or(std::string_view key, double fallback) const {
  auto v = optional_number(key);
  return v ? *v : fallback;
}

std::int64_t TomlReader::integer(std::string_view key) const {
  const toml::node* n = table_.get(key);
  if (!n) fail(key, "is required (an integer)");
  if (n->is_integer()) return n->as_integer()->get();
  if (n->is_floating_point()) {
    const double d = n->as_floating_point()->get();
    if (d == static_cast<double>(static_cast<std::int64_t>(d))) return static_cast<std::int64_t>(d);
  }
  fail(key, fmt::format("expected an integer, found {}", toml_type_name(*n)));
}

std::int64_t TomlReader::integer_or(std::string_view key, std::int64_t fallback) const {
  return has(key) ? integer(key) : fallback;
}

bool TomlReader::boolean_or(std::string_view key, bool fallback) const {
  const toml::node* n = table_.get(key);
  if (!n) return fallback;
  if (n->is_boolean()) return n->as_boolean()->get();
  fail(key, fmt::format("expected true or false, found {}", toml_type_name(*n)));
}

std::vector<std::string> TomlReader::string_list(std::string_view key) const {
  std::vector<std::string> out;
  const toml::node* n = table_.get(key);
  if (!n) return out;
  if (n->is_string()) {
    out.push_back(n->as_string()->get());
    return out;
  }
  if (!n->is_array()) fail(key, fmt::format("expected a string or an array of strings, found {}", toml_type_name(*n)));
  for (const auto& e : *n->as_array()) {
    if (!e.is_string()) fail_at(e, fmt::format("{}: expected strings in the array, found {}", key, toml_type_name(e)));
    out.push_back(e.as_string()->get());
  }
  return out;
}

const toml::table* TomlReader::optional_table(std::string_view key) const {
  const toml::node* n = table_.get(key);
  if (!n) return nullptr;
  if (!n->is_table()) fail(key, fmt::format("expected a table, found {}", toml_type_name(*n)));
  return n->as_table();
}

const toml::array* TomlReader::optional_array(std::string_view key) const {
  const toml::node* n = table_.get(key);
  if (!n) return nullptr;
  if (!n->is_array()) fail(key, fmt::format("expected an array, found {}", toml_type_name(*n)));
  return n->as_array();
}

void TomlReader::reject_unknown_keys(std::initializer_list<std::string_view> allowed) const {
  reject_unknown_keys(std::vector<std::string>(allowed.begin(), allowed.end()));
}

void TomlReader::reject_unknown_keys(const std::vector<std::string>& allowed) const {
  for (const auto& [k, v] : table_) {
    const std::string key(k.str());
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string hint = closest_match(key, allowed);
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    fail_at(v, fmt::format("unknown key '{}'{}; allowed keys are: {}", key,
                           hint.empty() ? "" : fmt::format(" (did you mean '{}'?)", hint), list));
  }
}

std::string closest_match(std::string_view word, const std::vector<std::string>& candidates) {
  auto distance = [](std::string_view a, std::string_view b) {
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      cur[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        const std::size_t sub = prev[j - 1] + (std::tolower(a[i - 1]) == std::tolower(b[j - 1]) ? 0 : 1);
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
      }
      std::swap(prev, cur);
    }
    return prev[b.size()];
  };
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const auto d = distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

}  // namespace solspace
