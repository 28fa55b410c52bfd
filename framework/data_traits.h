#pragma once

#include <array>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "framework/types.h"

namespace haystack {

/// The names of an enum's values as written in scenes. Specialise for each enum used in a Data:
///   template <> struct EnumNames<Method> {
///     static constexpr std::array<std::pair<std::string_view, Method>, 2> kValues{{...}};
///   };
template <class E>
struct EnumNames;

/// How a value of type T is read from and written to an attribute string.
/// `parse` returns false and sets `error` to a phrase such as `expected a number` (the caller adds
/// the attribute name and the text it was given).
template <class T, class Enable = void>
struct DataTraits;

namespace detail {

bool parseDouble(std::string_view token, double& out);
bool parseInteger(std::string_view token, long long& out);
std::vector<std::string_view> splitWhitespace(std::string_view text);
void appendDouble(std::string& out, double value);
std::string quoted(std::string_view text);

/// Reads all tokens of `text` as numbers.
bool parseNumbers(std::string_view text, std::vector<double>& out, std::string& error);
bool parseIndices(std::string_view text, std::vector<Index>& out, std::string& error);

}  // namespace detail

template <>
struct DataTraits<double> {
  static constexpr const char* kTypeName = "number";
  static bool parse(std::string_view text, double& out, std::string& error);
  static void print(const double& value, std::string& out) { detail::appendDouble(out, value); }
};

template <>
struct DataTraits<int> {
  static constexpr const char* kTypeName = "integer";
  static bool parse(std::string_view text, int& out, std::string& error);
  static void print(const int& value, std::string& out) { out += std::to_string(value); }
};

template <>
struct DataTraits<Index> {
  static constexpr const char* kTypeName = "non-negative integer";
  static bool parse(std::string_view text, Index& out, std::string& error);
  static void print(const Index& value, std::string& out) { out += std::to_string(value); }
};

template <>
struct DataTraits<bool> {
  static constexpr const char* kTypeName = "boolean";
  static bool parse(std::string_view text, bool& out, std::string& error);
  static void print(const bool& value, std::string& out) { out += value ? "1" : "0"; }
};

template <>
struct DataTraits<std::string> {
  static constexpr const char* kTypeName = "string";
  static bool parse(std::string_view text, std::string& out, std::string&) {
    out = std::string(text);
    return true;
  }
  static void print(const std::string& value, std::string& out) { out += value; }
};

template <>
struct DataTraits<Vec3> {
  static constexpr const char* kTypeName = "3-vector";
  static bool parse(std::string_view text, Vec3& out, std::string& error);
  static void print(const Vec3& value, std::string& out);
};

template <>
struct DataTraits<Vec6> {
  static constexpr const char* kTypeName = "6-vector";
  static bool parse(std::string_view text, Vec6& out, std::string& error);
  static void print(const Vec6& value, std::string& out);
};

template <>
struct DataTraits<Rigid3> {
  static constexpr const char* kTypeName = "rigid pose (x y z qx qy qz qw)";
  static bool parse(std::string_view text, Rigid3& out, std::string& error);
  static void print(const Rigid3& value, std::string& out);
};

template <>
struct DataTraits<std::vector<double>> {
  static constexpr const char* kTypeName = "list of numbers";
  static bool parse(std::string_view text, std::vector<double>& out, std::string& error) {
    return detail::parseNumbers(text, out, error);
  }
  static void print(const std::vector<double>& value, std::string& out);
};

template <>
struct DataTraits<std::vector<Index>> {
  static constexpr const char* kTypeName = "list of indices";
  static bool parse(std::string_view text, std::vector<Index>& out, std::string& error) {
    return detail::parseIndices(text, out, error);
  }
  static void print(const std::vector<Index>& value, std::string& out);
};

template <>
struct DataTraits<std::vector<std::string>> {
  static constexpr const char* kTypeName = "list of words";
  static bool parse(std::string_view text, std::vector<std::string>& out, std::string& error);
  static void print(const std::vector<std::string>& value, std::string& out);
};

/// Lists of fixed-size numeric tuples: points, 6-vectors.
template <int N>
struct DataTraits<std::vector<Eigen::Matrix<double, N, 1>>> {
  static constexpr const char* kTypeName = N == 3 ? "list of 3-vectors" : "list of vectors";
  static bool parse(std::string_view text, std::vector<Eigen::Matrix<double, N, 1>>& out,
                    std::string& error) {
    std::vector<double> numbers;
    if (!detail::parseNumbers(text, numbers, error)) return false;
    if (numbers.size() % N != 0) {
      error = "expected a multiple of " + std::to_string(N) + " numbers (" + std::to_string(N) +
              " per entry), got " + std::to_string(numbers.size()) + " numbers";
      return false;
    }
    out.resize(numbers.size() / N);
    for (std::size_t i = 0; i < out.size(); ++i)
      for (int k = 0; k < N; ++k) out[i][k] = numbers[i * N + k];
    return true;
  }
  static void print(const std::vector<Eigen::Matrix<double, N, 1>>& value, std::string& out) {
    for (std::size_t i = 0; i < value.size(); ++i)
      for (int k = 0; k < N; ++k) {
        if (i || k) out += ' ';
        detail::appendDouble(out, value[i][k]);
      }
  }
};

/// Lists of index tuples: edges, triangles, tetrahedra.
template <std::size_t N>
struct DataTraits<std::vector<std::array<Index, N>>> {
  static constexpr const char* kTypeName = "list of index tuples";
  static bool parse(std::string_view text, std::vector<std::array<Index, N>>& out,
                    std::string& error) {
    std::vector<Index> indices;
    if (!detail::parseIndices(text, indices, error)) return false;
    if (indices.size() % N != 0) {
      error = "expected a multiple of " + std::to_string(N) + " indices (" + std::to_string(N) +
              " per element), got " + std::to_string(indices.size()) + " indices";
      return false;
    }
    out.resize(indices.size() / N);
    for (std::size_t i = 0; i < out.size(); ++i)
      for (std::size_t k = 0; k < N; ++k) out[i][k] = indices[i * N + k];
    return true;
  }
  static void print(const std::vector<std::array<Index, N>>& value, std::string& out) {
    for (std::size_t i = 0; i < value.size(); ++i)
      for (std::size_t k = 0; k < N; ++k) {
        if (i || k) out += ' ';
        out += std::to_string(value[i][k]);
      }
  }
};

template <>
struct DataTraits<std::vector<Rigid3>> {
  static constexpr const char* kTypeName = "list of rigid poses";
  static bool parse(std::string_view text, std::vector<Rigid3>& out, std::string& error);
  static void print(const std::vector<Rigid3>& value, std::string& out);
};

/// Enums parse from their names and reject anything else, suggesting the closest name.
template <class E>
struct DataTraits<E, std::enable_if_t<std::is_enum_v<E>>> {
  static constexpr const char* kTypeName = "choice";
  static std::vector<std::string> names() {
    std::vector<std::string> result;
    for (const auto& entry : EnumNames<E>::kValues) result.emplace_back(entry.first);
    return result;
  }
  static bool parse(std::string_view text, E& out, std::string& error);
  static void print(const E& value, std::string& out) {
    for (const auto& entry : EnumNames<E>::kValues)
      if (entry.second == value) {
        out += entry.first;
        return;
      }
  }
};

std::string describeChoices(const std::vector<std::string>& names, std::string_view given);

template <class E>
bool DataTraits<E, std::enable_if_t<std::is_enum_v<E>>>::parse(std::string_view text, E& out,
                                                               std::string& error) {
  const auto tokens = detail::splitWhitespace(text);
  if (tokens.size() == 1) {
    for (const auto& entry : EnumNames<E>::kValues)
      if (entry.first == tokens[0]) {
        out = entry.second;
        return true;
      }
  }
  error = describeChoices(names(), text);
  return false;
}

}  // namespace haystack
