#include <lb/formats/escape.hpp>

namespace lb {
namespace {

// & < > " ' as entities, the apostrophe as `apos`; with `xml`, the whitespace an XML attribute
// would normalise as character references and the other control characters as '?'.
std::string escape_markup(const std::string& text, const char* apos, bool xml) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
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
      case '\'':
        out += apos;
        break;
      default:
        if (!xml || static_cast<unsigned char>(c) >= 0x20)
          out += c;
        else if (c == '\n')
          out += "&#10;";
        else if (c == '\r')
          out += "&#13;";
        else if (c == '\t')
          out += "&#9;";
        else
          out += '?';
    }
  }
  return out;
}

}  // namespace

std::string xml_escape(const std::string& text) { return escape_markup(text, "&apos;", true); }

std::string html_escape(const std::string& text) { return escape_markup(text, "&#39;", false); }

}  // namespace lb
