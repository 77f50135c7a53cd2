#pragma once
// Enum values and their names, written once as a constexpr table (as NLopt
// names its algorithms): to_string, from_string and the list of choices in
// messages all read the same table.
//
//   constexpr EnumName<Colour> kColours[] = {{Colour::red, "red"}, {Colour::grey, "grey"}, {Colour::grey, "gray"}};
//   name_of(kColours, Colour::grey)  -> "grey"   (the first entry of a value is its name)
//   value_of(kColours, "gray")       -> Colour::grey (a later entry of a value is an alias)
//   enum_names(kColours)             -> {"red", "grey"} (aliases are not listed)
//   enum_choices(kColours)           -> "red or grey"
//
// A table may be any array of structs with members `value` and `name`, so
// that it can carry more per value (e.g. a solver's flags).
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace solspace {

template <typename E>
struct EnumName {
  E value;
  std::string_view name;
};

// The name of `value`: its first entry's; "?" when the table lacks it.
template <typename Entry, std::size_t N>
constexpr std::string_view name_of(const Entry (&table)[N], decltype(Entry::value) value) {
  for (const auto& e : table)
    if (e.value == value) return e.name;
  return "?";
}

// The value called `name` (a name or an alias); nullopt when there is none.
template <typename Entry, std::size_t N>
constexpr std::optional<decltype(Entry::value)> value_of(const Entry (&table)[N], std::string_view name) {
  for (const auto& e : table)
    if (e.name == name) return e.value;
  return std::nullopt;
}

// The table's entry for `value`; the first entry when the table lacks it.
template <typename Entry, std::size_t N>
constexpr const Entry& entry_of(const Entry (&table)[N], decltype(Entry::value) value) {
  for (const auto& e : table)
    if (e.value == value) return e;
  return table[0];
}

// Every value's name, in table order, without the aliases.
template <typename Entry, std::size_t N>
std::vector<std::string> enum_names(const Entry (&table)[N]) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < N; ++i) {
    bool alias = false;
    for (std::size_t j = 0; j < i; ++j) alias = alias || table[j].value == table[i].value;
    if (!alias) names.emplace_back(table[i].name);
  }
  return names;
}

// The names for a message, as in "choose a, b or c".
template <typename Entry, std::size_t N>
std::string enum_choices(const Entry (&table)[N]) {
  const auto names = enum_names(table);
  std::string s;
  for (std::size_t k = 0; k < names.size(); ++k) s += (k == 0 ? "" : k + 1 == names.size() ? " or " : ", ") + names[k];
  return s;
}

}  // namespace solspace
