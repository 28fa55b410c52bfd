#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace haystack::components {

/// A problem found in a mesh file. what() is the complete phrase, `liver.msh:17: expected ...`.
/// Used inside the readers only: MeshLoader::init() turns it into an error() on `filename`.
class MeshFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads the whole file at `path` into `content`; on failure returns false with a phrase in
/// `error` (e.g. `cannot open "x.msh": Permission denied`).
bool readWholeFile(const std::string& path, std::string& content, std::string& error);

/// Walks through the text of a mesh file by tokens, lines or raw bytes, counting lines so that
/// every problem is reported as `label:line: message` (MeshFileError). The text must outlive the
/// cursor.
class MeshTextCursor {
 public:
  /// `first_line` is the line of the text's first character in the file (text inside XML).
  MeshTextCursor(std::string_view text, std::string label, int first_line = 1);

  const std::string& label() const { return label_; }
  /// 1-based line of the last token or line read (of the next one before anything was read).
  int line() const { return token_line_; }

  /// Whether only whitespace is left.
  bool atEnd();
  /// The next whitespace-separated token. At the end of the file, fails with
  /// `unexpected end of file, expected <what>`.
  std::string_view token(std::string_view what);
  /// The next token without consuming it; empty at the end of the file.
  std::string_view peekToken();
  /// The next line that is not blank, split into tokens; false at the end of the file.
  bool nextLine(std::vector<std::string_view>& tokens);
  /// The rest of the current line, as written (without the line break); consumes the line break.
  std::string_view restOfLine();
  /// Skips what is left of the current line, line break included (before a binary block).
  void skipLineEnd();
  /// Skips lines until an empty one (VTK's METADATA blocks end with one).
  void skipToBlankLine();
  /// Bytes left after the current position.
  std::size_t remaining() const { return text_.size() - pos_; }
  /// The next `count` bytes as they are (binary blocks); fails at the end of the file.
  std::string_view bytes(std::size_t count, std::string_view what);

  /// `token` as a finite number; fails with `expected a number for <what>, got "x"` or
  /// `<what> is not a finite number: "nan"`.
  double number(std::string_view token, std::string_view what) const;
  /// `token` as an integer; fails with `expected an integer for <what>, got "x"`.
  long long integer(std::string_view token, std::string_view what) const;
  /// `token` as an integer in [min, max]; fails with `expected ... <what> ..., got "x"`.
  long long integerIn(std::string_view token, long long min, long long max,
                      std::string_view what) const;

  /// Throws MeshFileError `label:line(): message`.
  [[noreturn]] void fail(const std::string& message) const;
  [[noreturn]] void failAt(int line, const std::string& message) const;

 private:
  void advance(std::size_t count);
  /// The number of the last line of the text (where an unexpected end of file is reported).
  int lastLine() const;
  void skipWhitespace();

  std::string_view text_;
  std::string label_;
  std::size_t pos_ = 0;
  int line_ = 1;        // line of pos_
  int token_line_ = 1;  // line of the last token or line returned
};

/// Parses a number as the readers do: false when it is not a number, `finite` false for NaN/inf.
bool parseMeshNumber(std::string_view token, double& out, bool& finite);
bool parseMeshInteger(std::string_view token, long long& out);
/// `"text"`, shortened when long, for messages.
std::string quotedToken(std::string_view token);

}  // namespace haystack::components
