#pragma once
// Tables of plain parameter structs read field by field: each field's key, its member (int,
// double or bool) and its bounds. Omitted fields keep the struct's defaults.
#include <span>
#include <variant>

#include "scene_internal.hpp"

namespace cobuild::sim::scene_detail {

template <class Params>
struct Field {
  std::string_view key;
  std::variant<int Params::*, double Params::*, bool Params::*> member;
  Bounds bounds = Bounds::any();
};

template <class Params>
std::vector<std::string_view> field_keys(std::span<const Field<Params>> fields,
                                         std::initializer_list<std::string_view> extra) {
  std::vector<std::string_view> keys(extra);
  for (const auto& field : fields)
    keys.push_back(field.key);
  return keys;
}

template <class Params>
void read_fields(const Table& table, std::span<const Field<Params>> fields, Params& params) {
  for (const auto& field : fields) {
    if (const auto* as_int = std::get_if<int Params::*>(&field.member)) {
      params.** as_int = table.integer(field.key, params.**as_int, field.bounds);
    } else if (const auto* as_double = std::get_if<double Params::*>(&field.member)) {
      params.** as_double = table.number(field.key, params.**as_double, field.bounds);
    } else {
      const auto member = std::get<bool Params::*>(field.member);
      params.*member = table.boolean(field.key, params.*member);
    }
  }
}

inline const toml::table* sub_table(const Table& parent, std::string_view key) {
  const toml::node* node = parent.find(key);
  if (node == nullptr) return nullptr;
  const auto* table = node->as_table();
  if (table == nullptr) parent.fail(key, "expected a table, got " + type_phrase(*node));
  return table;
}

}  // namespace cobuild::sim::scene_detail
