#include "framework/xml_writer.h"

#include "framework/error.h"

namespace haystack {

std::string xmlEscaped(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

XmlWriter::XmlWriter(std::ostream& out) : out_(out) { out_ << "<?xml version=\"1.0\"?>\n"; }

void XmlWriter::comment(const std::string& text) {
  std::string body = text;
  for (std::size_t at; (at = body.find("--")) != std::string::npos;) body.replace(at, 2, "- -");
  out_ << std::string(2 * open_.size(), ' ') << "<!-- " << body << " -->\n";
}

void XmlWriter::start(const std::string& tag, const XmlAttributes& attributes) {
  out_ << std::string(2 * open_.size(), ' ') << '<' << tag;
  for (const auto& [name, value] : attributes)
    out_ << ' ' << name << "=\"" << xmlEscaped(value) << '"';
}

void XmlWriter::open(const std::string& tag, const XmlAttributes& attributes) {
  start(tag, attributes);
  out_ << ">\n";
  open_.push_back(tag);
}

void XmlWriter::element(const std::string& tag, const XmlAttributes& attributes) {
  start(tag, attributes);
  out_ << "/>\n";
}

void XmlWriter::close() {
  HAYSTACK_ASSERT(!open_.empty(), "XML writer: close() with no element open");
  out_ << std::string(2 * (open_.size() - 1), ' ') << "</" << open_.back() << ">\n";
  open_.pop_back();
}

std::ostream& XmlWriter::text() { return out_ << std::string(2 * open_.size(), ' '); }

}  // namespace haystack
