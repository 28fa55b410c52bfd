#include "components/loader/ply_check.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <string_view>
#include <vector>

#include "components/loader/mesh_text_cursor.h"

namespace haystack::components {

namespace {

std::string lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

/// The words of a line as assimp splits them: at spaces and tabs.
std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  for (std::size_t begin = line.find_first_not_of(" \t"); begin != std::string_view::npos;) {
    const std::size_t end = line.find_first_of(" \t", begin);
    out.push_back(line.substr(begin, end == std::string_view::npos ? end : end - begin));
    begin = line.find_first_not_of(" \t", end);
  }
  return out;
}

/// A line break assimp's line reader mishandles: a lone '\r', a form feed, a NUL byte.
bool hasBadBreak(std::string_view line) {
  return line.find_first_of(std::string_view("\r\f\0", 3)) != std::string_view::npos;
}

constexpr const char* kBadBreak =
    "a line break of the PLY file that is not \"\\n\" or \"\\r\\n\" (a lone carriage return, a "
    "form feed or a NUL byte)";

/// A non-negative decimal integer of up to 18 digits (assimp reads list counts so).
bool smallInteger(std::string_view word, unsigned long long& out) {
  if (word.empty() || word.size() > 18) return false;
  out = 0;
  for (char c : word) {
    if (c < '0' || c > '9') return false;
    out = out * 10 + static_cast<unsigned long long>(c - '0');
  }
  return true;
}

struct Type {
  std::size_t size = 0;  // bytes; 0: unknown
  bool is_signed = false;
  bool integer = false;
};

Type typeOf(std::string_view name) {
  static const std::map<std::string_view, Type> kTypes = {
      {"char", {1, true, true}},    {"int8", {1, true, true}},     {"uchar", {1, false, true}},
      {"uint8", {1, false, true}},  {"short", {2, true, true}},    {"int16", {2, true, true}},
      {"ushort", {2, false, true}}, {"uint16", {2, false, true}},  {"int", {4, true, true}},
      {"int32", {4, true, true}},   {"uint", {4, false, true}},    {"uint32", {4, false, true}},
      {"float", {4, true, false}},  {"float32", {4, true, false}}, {"double", {8, true, false}},
      {"float64", {8, true, false}}};
  const auto it = kTypes.find(name);
  return it == kTypes.end() ? Type{} : it->second;
}

struct Property {
  std::string name;
  bool list = false;
  Type count;  // a list's
  Type value;
};

struct Element {
  std::string name;
  unsigned long long count = 0;
  int line = 0;
  std::vector<Property> properties;
};

class PlyCheck {
 public:
  PlyCheck(const std::string& path, const std::string& text) : path_(path), text_(text) {}

  bool run(std::string& error) {
    if (!header(error)) return false;
    return format_ == Format::kAscii ? asciiData(error) : binaryData(error);
  }

 private:
  enum class Format { kNone, kAscii, kLittleEndian, kBigEndian };

  /// The next line, without its "\n" or "\r\n"; false at the end of the text.
  bool nextLine(std::string_view& line, bool& ended) {
    if (pos_ >= text_.size()) return false;
    const std::size_t newline = text_.find('\n', pos_);
    ended = newline != std::string::npos;
    const std::size_t end = ended ? newline : text_.size();
    line = std::string_view(text_).substr(pos_, end - pos_);
    pos_ = ended ? newline + 1 : text_.size();
    ++line_;
    if (ended && !line.empty() && line.back() == '\r') line.remove_suffix(1);
    return true;
  }

  bool fail(int line, const std::string& message, std::string& error) const {
    error = path_ + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + message;
    return false;
  }

  bool header(std::string& error) {
    std::string_view line;
    bool ended = false;
    while (nextLine(line, ended)) {
      if (hasBadBreak(line)) return fail(line_, kBadBreak, error);
      const std::vector<std::string_view> w = words(line);
      if (w.empty()) continue;  // assimp skips blank lines
      if (w[0] == "end_header") {
        if (!ended) break;  // the data cannot start
        if (w.size() > 1) return fail(line_, "a PLY 'end_header' line with more after it", error);
        return checkHeader(error);
      }
      // Assimp takes the property lines right after an element's line (blank lines aside) as
      // its properties and ignores any later one: the element would lose them.
      const bool property_follows = in_properties_;
      in_properties_ = w[0] == "property" || w[0] == "element";
      if (w[0] == "property" && !property_follows)
        return fail(line_,
                    "a PLY property line that does not follow its element's line or another "
                    "property (assimp would drop it)",
                    error);
      if (w[0] == "ply" || w[0] == "comment" || w[0] == "obj_info") continue;
      if (w[0] != "format" && w[0] != "element" && w[0] != "property")
        return fail(line_,
                    "an unknown PLY header keyword '" + std::string(w[0].substr(0, 40)) + "'",
                    error);
      if (w.size() < 2)
        return fail(line_, "a PLY '" + std::string(w[0]) + "' line without its values", error);
      if (w[0] == "format") {
        if (format_ != Format::kNone) return fail(line_, "a second PLY 'format' line", error);
        if (w[1] == "ascii")
          format_ = Format::kAscii;
        else if (w[1] == "binary_little_endian")
          format_ = Format::kLittleEndian;
        else if (w[1] == "binary_big_endian")
          format_ = Format::kBigEndian;
        else
          return fail(line_, "unknown PLY format '" + std::string(w[1]) + "'", error);
      } else if (w[0] == "element") {
        Element e;
        e.name = lowercase(std::string(w[1]));
        e.line = line_;
        // Assimp skips the data of an element it does not know without reading it, and then
        // takes that element's data for the next one's (the vertices of a file with a 'camera'
        // element before them would be the camera's values).
        static const char* const kKnown[] = {"vertex", "face", "tristrips", "edge", "material"};
        if (std::find(std::begin(kKnown), std::end(kKnown), e.name) == std::end(kKnown))
          return fail(line_,
                      "PLY element '" + std::string(w[1].substr(0, 40)) +
                          "': assimp 5.2 reads only elements vertex, face, tristrips, edge and "
                          "material (it would read this one's data as the next element's)",
                      error);
        for (const Element& previous : elements_)
          if (previous.name == e.name)
            return fail(line_,
                        "PLY element '" + e.name + "' declared a second time (first at line " +
                            std::to_string(previous.line) + ")",
                        error);
        if (w.size() < 3 || !smallInteger(w[2], e.count))
          return fail(line_, "PLY element '" + e.name + "' without a count of instances", error);
        elements_.push_back(std::move(e));
        bool face = false, strips = false;
        for (const Element& x : elements_) {
          face = face || x.name == "face";
          strips = strips || x.name == "tristrips";
        }
        if (face && strips)
          return fail(line_, "PLY elements 'face' and 'tristrips' in one file are not supported",
                      error);
      } else if (w[0] == "property") {
        if (elements_.empty()) return fail(line_, "a PLY property before any element", error);
        Property p;
        p.list = w[1] == "list";
        if (p.list) {
          if (w.size() < 5) return fail(line_, "a PLY list property without its types", error);
          p.count = typeOf(w[2]);
          p.value = typeOf(w[3]);
          if (!p.count.integer)
            return fail(line_,
                        "PLY list count type '" + std::string(w[2]) + "' is not an integer type",
                        error);
        } else {
          if (w.size() < 3) return fail(line_, "a PLY property without a name", error);
          p.value = typeOf(w[1]);
        }
        if (p.value.size == 0)
          return fail(line_, "unknown PLY type '" + std::string(w[p.list ? 3 : 1]) + "'", error);
        p.name = std::string(w[p.list ? 4 : 2]);
        for (const Property& previous : elements_.back().properties)
          if (previous.name == p.name)
            return fail(line_,
                        "PLY property '" + p.name.substr(0, 40) + "' of element '" +
                            elements_.back().name + "' declared a second time",
                        error);
        elements_.back().properties.push_back(std::move(p));
      }
    }
    return fail(0, "not a PLY file: no line \"end_header\" ends its header", error);
  }

  bool checkHeader(std::string& error) const {
    if (format_ == Format::kNone) return fail(0, "no PLY 'format' line", error);
    for (const Element& e : elements_)
      if (e.count > 0 && e.properties.empty())
        return fail(e.line, "PLY element '" + e.name + "' has instances but no property", error);
    return true;
  }

  bool truncated(const Element& e, unsigned long long instances, std::string& error) const {
    return fail(e.line,
                "the PLY data ends after " + std::to_string(instances) + " of the " +
                    std::to_string(e.count) + " instances of element '" + e.name + "'",
                error);
  }

  bool binaryData(std::string& error) {
    const bool big = format_ == Format::kBigEndian;
    for (const Element& e : elements_) {
      std::size_t least = 0;  // bytes an instance takes at least: its scalars, its lists' counts
      for (const Property& p : e.properties) least += p.list ? p.count.size : p.value.size;
      if (e.count == 0) continue;  // checkHeader: an element with instances has a property
      if (e.count > (text_.size() - pos_) / least)
        return truncated(e, (text_.size() - pos_) / least, error);
      for (unsigned long long i = 0; i < e.count; ++i) {
        for (const Property& p : e.properties) {
          const std::size_t left = text_.size() - pos_;
          if (!p.list) {
            if (left < p.value.size) return truncated(e, i, error);
            pos_ += p.value.size;
            continue;
          }
          if (left < p.count.size) return truncated(e, i, error);
          unsigned long long n = 0;
          for (std::size_t k = 0; k < p.count.size; ++k)
            n = (n << 8) |
                static_cast<unsigned char>(text_[pos_ + (big ? k : p.count.size - 1 - k)]);
          pos_ += p.count.size;
          if (p.count.is_signed && (n >> (8 * p.count.size - 1)) != 0)
            return fail(e.line, "a list of negative length in element '" + e.name + "'", error);
          if (n > (text_.size() - pos_) / p.value.size)
            return fail(e.line,
                        "a list of " + std::to_string(n) + " values in instance " +
                            std::to_string(i) + " of element '" + e.name +
                            "', more than the data holds",
                        error);
          pos_ += static_cast<std::size_t>(n) * p.value.size;
        }
      }
    }
    return true;
  }

  bool asciiData(std::string& error) {
    std::string_view line;
    bool ended = false;
    for (const Element& e : elements_) {
      for (unsigned long long i = 0; i < e.count; ++i) {
        // One instance per line, as assimp reads them; it skips blank lines.
        std::vector<std::string_view> w;
        while (w.empty()) {
          if (!nextLine(line, ended)) return truncated(e, i, error);
          if (hasBadBreak(line)) return fail(line_, kBadBreak, error);
          w = words(line);
        }
        std::size_t k = 0;
        for (const Property& p : e.properties) {
          if (k >= w.size())
            return fail(line_, "too few values for an instance of PLY element '" + e.name + "'",
                        error);
          if (!p.list) {
            ++k;
            continue;
          }
          unsigned long long n = 0;
          if (!smallInteger(w[k], n))
            return fail(line_, "PLY list length '" + std::string(w[k]) + "' is not a count", error);
          ++k;
          if (n > w.size() - k)
            return fail(line_,
                        "a PLY list of " + std::to_string(n) + " values on a line that has " +
                            std::to_string(w.size() - k),
                        error);
          k += static_cast<std::size_t>(n);
        }
      }
    }
    while (nextLine(line, ended))
      if (hasBadBreak(line)) return fail(line_, kBadBreak, error);
    return true;
  }

  const std::string& path_;
  const std::string& text_;
  std::size_t pos_ = 0;
  int line_ = 0;
  Format format_ = Format::kNone;
  bool in_properties_ = false;  // the last non-blank header line was an element or a property
  std::vector<Element> elements_;
};

}  // namespace

bool checkPlyForAssimp(const std::string& path, std::string& error) {
  const std::string extension = lowercase(std::filesystem::path(path).extension().string());
  if (extension == ".stl" || extension == ".obj") return true;
  std::string text, unread;
  if (!readWholeFile(path, text, unread)) return true;  // assimp says why
  if (extension != ".ply" && lowercase(text.substr(0, 200)).find("ply") == std::string::npos)
    return true;
  return PlyCheck(path, text).run(error);
}

}  // namespace haystack::components
