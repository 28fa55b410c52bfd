#include "components/loader/mesh_text_cursor.h"

#include "framework/data_traits.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

namespace haystack::components {

namespace {

bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

}  // namespace

bool readWholeFile(const std::string& path, std::string& content, std::string& error) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) {
    error = "cannot open \"" + path + "\": " + std::strerror(errno);
    return false;
  }
  const std::streamoff size = in.tellg();
  in.seekg(0);
  content.resize(size > 0 ? static_cast<std::size_t>(size) : 0);
  if (size < 0 || !in.read(content.data(), size)) {
    error = "cannot read \"" + path + "\"";
    return false;
  }
  return true;
}

bool parseMeshNumber(std::string_view token, double& out, bool& finite) {
  if (token.empty()) return false;
  const char* begin = token.data();
  const char* end = token.data() + token.size();
  if (*begin == '+') ++begin;  // from_chars rejects a leading '+', which writers may emit
  auto [ptr, ec] = std::from_chars(begin, end, out);
  if (ec == std::errc::result_out_of_range && ptr == end) {
    finite = false;
    return true;
  }
  if (ec != std::errc() || ptr != end) return false;
  finite = std::isfinite(out);
  return true;
}

bool parseMeshInteger(std::string_view token, long long& out) {
  return detail::parseInteger(token, out);
}

std::string quotedToken(std::string_view token) {
  constexpr std::size_t kMax = 40;
  std::string shown(token.substr(0, kMax));
  if (token.size() > kMax) shown += "...";
  return "\"" + shown + "\"";
}

MeshTextCursor::MeshTextCursor(std::string_view text, std::string label, int first_line)
    : text_(text), label_(std::move(label)), line_(first_line), token_line_(first_line) {}

void MeshTextCursor::advance(std::size_t count) {
  for (std::size_t i = 0; i < count && pos_ < text_.size(); ++i, ++pos_)
    if (text_[pos_] == '\n') ++line_;
}

void MeshTextCursor::skipWhitespace() {
  while (pos_ < text_.size() && isSpace(text_[pos_])) {
    if (text_[pos_] == '\n') ++line_;
    ++pos_;
  }
}

int MeshTextCursor::lastLine() const {
  return !text_.empty() && text_.back() == '\n' ? line_ - 1 : line_;
}

bool MeshTextCursor::atEnd() {
  skipWhitespace();
  return pos_ >= text_.size();
}

std::string_view MeshTextCursor::token(std::string_view what) {
  skipWhitespace();
  if (pos_ >= text_.size()) {
    token_line_ = lastLine();
    fail("unexpected end of file, expected " + std::string(what));
  }
  token_line_ = line_;
  const std::size_t start = pos_;
  while (pos_ < text_.size() && !isSpace(text_[pos_])) ++pos_;
  return text_.substr(start, pos_ - start);
}

std::string_view MeshTextCursor::peekToken() {
  skipWhitespace();
  std::size_t end = pos_;
  while (end < text_.size() && !isSpace(text_[end])) ++end;
  return text_.substr(pos_, end - pos_);
}

bool MeshTextCursor::nextLine(std::vector<std::string_view>& tokens) {
  tokens.clear();
  while (pos_ < text_.size()) {
    std::size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    const std::string_view content = text_.substr(pos_, end - pos_);
    token_line_ = line_;
    pos_ = end < text_.size() ? end + 1 : end;
    if (end < text_.size()) ++line_;
    std::size_t i = 0;
    while (i < content.size()) {
      while (i < content.size() && isSpace(content[i])) ++i;
      std::size_t j = i;
      while (j < content.size() && !isSpace(content[j])) ++j;
      if (j > i) tokens.push_back(content.substr(i, j - i));
      i = j;
    }
    if (!tokens.empty()) return true;
  }
  token_line_ = lastLine();
  return false;
}

std::string_view MeshTextCursor::restOfLine() {
  std::size_t end = text_.find('\n', pos_);
  if (end == std::string_view::npos) end = text_.size();
  std::string_view content = text_.substr(pos_, end - pos_);
  if (!content.empty() && content.back() == '\r') content.remove_suffix(1);
  token_line_ = line_;
  pos_ = end < text_.size() ? end + 1 : end;
  if (end < text_.size()) ++line_;
  return content;
}

void MeshTextCursor::skipLineEnd() {
  while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  if (pos_ < text_.size()) {
    ++pos_;
    ++line_;
  }
}

void MeshTextCursor::skipToBlankLine() {
  while (pos_ < text_.size()) {
    const std::string_view content = restOfLine();
    bool blank = true;
    for (char c : content) blank = blank && isSpace(c);
    if (blank) return;
  }
}

std::string_view MeshTextCursor::bytes(std::size_t count, std::string_view what) {
  token_line_ = line_;
  if (text_.size() - pos_ < count)
    fail("unexpected end of file in " + std::string(what) + ": expected " + std::to_string(count) +
         " bytes, " + std::to_string(text_.size() - pos_) + " left");
  const std::string_view out = text_.substr(pos_, count);
  advance(count);
  return out;
}

double MeshTextCursor::number(std::string_view token, std::string_view what) const {
  double value = 0;
  bool finite = true;
  if (!parseMeshNumber(token, value, finite))
    fail("expected a number for " + std::string(what) + ", got " + quotedToken(token));
  if (!finite) fail(std::string(what) + " is not a finite number: " + quotedToken(token));
  return value;
}

long long MeshTextCursor::integer(std::string_view token, std::string_view what) const {
  long long value = 0;
  if (!parseMeshInteger(token, value))
    fail("expected an integer for " + std::string(what) + ", got " + quotedToken(token));
  return value;
}

long long MeshTextCursor::integerIn(std::string_view token, long long min, long long max,
                                    std::string_view what) const {
  long long value = 0;
  if (!parseMeshInteger(token, value) || value < min || value > max) {
    std::string range =
        max == std::numeric_limits<long long>::max()
            ? (min == 0 ? "a non-negative integer" : "an integer >= " + std::to_string(min))
            : "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
    fail("expected " + range + " for " + std::string(what) + ", got " + quotedToken(token));
  }
  return value;
}

void MeshTextCursor::fail(const std::string& message) const { failAt(token_line_, message); }

void MeshTextCursor::failAt(int line, const std::string& message) const {
  throw MeshFileError(label_ + ":" + std::to_string(line) + ": " + message);
}

}  // namespace haystack::components
