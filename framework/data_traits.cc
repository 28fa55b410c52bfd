#include "framework/data_traits.h"

#include <charconv>
#include <cmath>

#include "framework/string_distance.h"

namespace haystack {
namespace detail {

std::string quoted(std::string_view text) {
  constexpr std::size_t kMax = 60;  // long lists are cut in messages
  std::string shown(text.substr(0, kMax));
  if (text.size() > kMax) shown += "...";
  return "\"" + shown + "\"";
}

std::vector<std::string_view> splitWhitespace(std::string_view text) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    std::size_t j = i;
    while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j]))) ++j;
    if (j > i) tokens.push_back(text.substr(i, j - i));
    i = j;
  }
  return tokens;
}

bool parseDouble(std::string_view token, double& out) {
  if (token.empty()) return false;
  const char* begin = token.data();
  const char* end = token.data() + token.size();
  if (*begin == '+') ++begin;  // from_chars rejects a leading '+', SOFA scenes may have it
  auto [ptr, ec] = std::from_chars(begin, end, out);
  if (ec != std::errc() || ptr != end) return false;
  return std::isfinite(out);
}

bool parseInteger(std::string_view token, long long& out) {
  if (token.empty()) return false;
  const char* begin = token.data();
  const char* end = token.data() + token.size();
  if (*begin == '+') ++begin;
  auto [ptr, ec] = std::from_chars(begin, end, out);
  return ec == std::errc() && ptr == end;
}

void appendDouble(std::string& out, double value) {
  // Shortest text that reads back to the same double.
  char buffer[32];
  auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, ptr);
}

bool parseNumbers(std::string_view text, std::vector<double>& out, std::string& error) {
  const auto tokens = splitWhitespace(text);
  out.resize(tokens.size());
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    if (!parseDouble(tokens[i], out[i])) {
      error =
          "expected a number, got " + quoted(tokens[i]) + " (entry " + std::to_string(i + 1) + ")";
      return false;
    }
  }
  return true;
}

bool parseIndices(std::string_view text, std::vector<Index>& out, std::string& error) {
  const auto tokens = splitWhitespace(text);
  out.resize(tokens.size());
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    long long value = 0;
    if (!parseInteger(tokens[i], value) || value < 0 || value > 0xffffffffLL) {
      error = "expected a non-negative integer, got " + quoted(tokens[i]) + " (entry " +
              std::to_string(i + 1) + ")";
      return false;
    }
    out[i] = static_cast<Index>(value);
  }
  return true;
}

}  // namespace detail

namespace {

bool parseFixedNumbers(std::string_view text, double* out, std::size_t n, const char* what,
                       std::string& error) {
  std::vector<double> numbers;
  if (!detail::parseNumbers(text, numbers, error)) return false;
  if (numbers.size() != n) {
    error = std::string("expected ") + what + ", got " + std::to_string(numbers.size()) +
            " numbers in " + detail::quoted(text);
    return false;
  }
  for (std::size_t i = 0; i < n; ++i) out[i] = numbers[i];
  return true;
}

bool rigidFromNumbers(const double* v, Rigid3& out, std::string& error) {
  out.center = Vec3(v[0], v[1], v[2]);
  Quat q(v[6], v[3], v[4], v[5]);  // Eigen's constructor is (w, x, y, z)
  const double norm = q.norm();
  // A hand-written quaternion has a few digits: accept rounding, reject a wrong one.
  if (std::abs(norm - 1.0) > 1e-3) {
    std::string shown;
    detail::appendDouble(shown, norm);
    error = "expected a unit quaternion qx qy qz qw, got one of norm " + shown;
    return false;
  }
  q.normalize();
  out.orientation = q;
  return true;
}

void appendRigid(const Rigid3& r, std::string& out) {
  const double v[7] = {r.center.x(),      r.center.y(),      r.center.z(),     r.orientation.x(),
                       r.orientation.y(), r.orientation.z(), r.orientation.w()};
  for (int i = 0; i < 7; ++i) {
    if (i) out += ' ';
    detail::appendDouble(out, v[i]);
  }
}

}  // namespace

bool DataTraits<double>::parse(std::string_view text, double& out, std::string& error) {
  const auto tokens = detail::splitWhitespace(text);
  if (tokens.size() != 1 || !detail::parseDouble(tokens[0], out)) {
    error = "expected a number, got " + detail::quoted(text);
    return false;
  }
  return true;
}

bool DataTraits<int>::parse(std::string_view text, int& out, std::string& error) {
  const auto tokens = detail::splitWhitespace(text);
  long long value = 0;
  if (tokens.size() != 1 || !detail::parseInteger(tokens[0], value) || value < -2147483648LL ||
      value > 2147483647LL) {
    error = "expected an integer, got " + detail::quoted(text);
    return false;
  }
  out = static_cast<int>(value);
  return true;
}

bool DataTraits<Index>::parse(std::string_view text, Index& out, std::string& error) {
  const auto tokens = detail::splitWhitespace(text);
  long long value = 0;
  if (tokens.size() != 1 || !detail::parseInteger(tokens[0], value) || value < 0 ||
      value > 0xffffffffLL) {
    error = "expected a non-negative integer, got " + detail::quoted(text);
    return false;
  }
  out = static_cast<Index>(value);
  return true;
}

bool DataTraits<bool>::parse(std::string_view text, bool& out, std::string& error) {
  const auto tokens = detail::splitWhitespace(text);
  if (tokens.size() == 1) {
    const auto t = tokens[0];
    if (t == "1" || t == "true" || t == "True" || t == "TRUE") {
      out = true;
      return true;
    }
    if (t == "0" || t == "false" || t == "False" || t == "FALSE") {
      out = false;
      return true;
    }
  }
  error = "expected a boolean (0, 1, true or false), got " + detail::quoted(text);
  return false;
}

bool DataTraits<Vec3>::parse(std::string_view text, Vec3& out, std::string& error) {
  return parseFixedNumbers(text, out.data(), 3, "3 numbers (x y z)", error);
}

void DataTraits<Vec3>::print(const Vec3& value, std::string& out) {
  for (int i = 0; i < 3; ++i) {
    if (i) out += ' ';
    detail::appendDouble(out, value[i]);
  }
}

bool DataTraits<Vec6>::parse(std::string_view text, Vec6& out, std::string& error) {
  return parseFixedNumbers(text, out.data(), 6, "6 numbers", error);
}

void DataTraits<Vec6>::print(const Vec6& value, std::string& out) {
  for (int i = 0; i < 6; ++i) {
    if (i) out += ' ';
    detail::appendDouble(out, value[i]);
  }
}

bool DataTraits<Rigid3>::parse(std::string_view text, Rigid3& out, std::string& error) {
  double v[7];
  if (!parseFixedNumbers(text, v, 7, "7 numbers (x y z qx qy qz qw)", error)) return false;
  return rigidFromNumbers(v, out, error);
}

void DataTraits<Rigid3>::print(const Rigid3& value, std::string& out) { appendRigid(value, out); }

void DataTraits<std::vector<double>>::print(const std::vector<double>& value, std::string& out) {
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (i) out += ' ';
    detail::appendDouble(out, value[i]);
  }
}

void DataTraits<std::vector<Index>>::print(const std::vector<Index>& value, std::string& out) {
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (i) out += ' ';
    out += std::to_string(value[i]);
  }
}

bool DataTraits<std::vector<std::string>>::parse(std::string_view text,
                                                 std::vector<std::string>& out, std::string&) {
  out.clear();
  for (auto token : detail::splitWhitespace(text)) out.emplace_back(token);
  return true;
}

void DataTraits<std::vector<std::string>>::print(const std::vector<std::string>& value,
                                                 std::string& out) {
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (i) out += ' ';
    out += value[i];
  }
}

bool DataTraits<std::vector<Rigid3>>::parse(std::string_view text, std::vector<Rigid3>& out,
                                            std::string& error) {
  std::vector<double> numbers;
  if (!detail::parseNumbers(text, numbers, error)) return false;
  if (numbers.size() % 7 != 0) {
    error = "expected a multiple of 7 numbers (x y z qx qy qz qw per pose), got " +
            std::to_string(numbers.size()) + " numbers";
    return false;
  }
  out.resize(numbers.size() / 7);
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (!rigidFromNumbers(&numbers[7 * i], out[i], error)) {
      error += " (pose " + std::to_string(i + 1) + ")";
      return false;
    }
  }
  return true;
}

void DataTraits<std::vector<Rigid3>>::print(const std::vector<Rigid3>& value, std::string& out) {
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (i) out += ' ';
    appendRigid(value[i], out);
  }
}

std::string describeChoices(const std::vector<std::string>& names, std::string_view given) {
  std::string out = "expected one of ";
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) out += ", ";
    out += names[i];
  }
  out += ", got " + detail::quoted(given);
  out += didYouMean(given, names);
  return out;
}

}  // namespace haystack
