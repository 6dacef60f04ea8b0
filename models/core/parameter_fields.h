#pragma once
// The one convention of a component (models/*/X.h) for its parameters:
//
//   XParams<T>        a struct of T-valued physical parameters, SI;
//   kXParameters[]    its ParameterInfo table (parameter_info.h): one row per field, in field order,
//                     under the field's own name;
//   kXFields<T>       the same fields as member pointers with their names (HYDROID_FIELD writes
//                     each name once), static_assert-ed against the table by fields_match_table;
//   X_defaults<T>()   the struct at the table's default values (params_from_defaults);
//   XSmoothing        fixed numerical constants (regularisation widths): never a table row, never
//                     fitted, passed to the component's functions with a default.
//
// Systems and fits then read and write a component's parameters through kXFields (by name or in
// table order), never by hand-written row indices.

#include <array>
#include <cstddef>

#include "models/core/parameter_info.h"

namespace hydroid {

/// One field of a parameter struct: its name (the table row's) and its member pointer.
template <typename Params, typename T>
struct ParameterField {
  const char* name;
  T Params::*member;
};

/// A parameter struct's fields in table order.
template <typename Params, typename T, std::size_t N>
using ParameterFields = std::array<ParameterField<Params, T>, N>;

/// {"field", &Params::field}: the name is the member's own spelling.
#define HYDROID_FIELD(Params, field) ::hydroid::ParameterField<Params, decltype(Params::field)>{#field, &Params::field}

namespace parameter_fields_detail {
constexpr bool same_text(const char* a, const char* b) {
  while (*a != '\0' && *a == *b) {
    ++a;
    ++b;
  }
  return *a == *b;
}
}  // namespace parameter_fields_detail

/// True when the table has one row per field, in field order, named as the field (compile time).
template <typename Params, typename T, std::size_t N, std::size_t M>
constexpr bool fields_match_table(const ParameterFields<Params, T, N>& fields, const ParameterInfo (&table)[M]) {
  if (N != M) return false;
  for (std::size_t i = 0; i < N; ++i)
    if (!parameter_fields_detail::same_text(fields[i].name, table[i].name)) return false;
  return true;
}

/// Every field at its table row's default value.
template <typename Params, typename T, std::size_t N>
Params params_from_defaults(const ParameterFields<Params, T, N>& fields, const ParameterInfo (&table)[N]) {
  Params p{};
  for (std::size_t i = 0; i < N; ++i) p.*fields[i].member = T(table[i].default_value);
  return p;
}

/// Field i from values[i]: a parameter block in table order.
template <typename Params, typename T, std::size_t N>
Params params_from_block(const ParameterFields<Params, T, N>& fields, const T* values) {
  Params p{};
  for (std::size_t i = 0; i < N; ++i) p.*fields[i].member = values[i];
  return p;
}

/// Field i from values[index[i]]: a system's flat parameter vector, index resolved by name once.
template <typename Params, typename T, std::size_t N>
Params params_from_vector(const ParameterFields<Params, T, N>& fields, const T* values,
                          const std::array<std::size_t, N>& index) {
  Params p{};
  for (std::size_t i = 0; i < N; ++i) p.*fields[i].member = values[index[i]];
  return p;
}

/// The fields' values in table order (the inverse of params_from_block).
template <typename Params, typename T, std::size_t N>
std::array<T, N> params_to_block(const ParameterFields<Params, T, N>& fields, const Params& p) {
  std::array<T, N> values{};
  for (std::size_t i = 0; i < N; ++i) values[i] = p.*fields[i].member;
  return values;
}

}  // namespace hydroid
