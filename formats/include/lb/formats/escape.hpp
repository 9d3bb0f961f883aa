#pragma once
// Escaping text for the markup the bench writes: XML (JUnit reports, attribute values
// included) and HTML (the reports and sweep pages).
#include <string>

namespace lb {

// XML character data and attribute values: & < > " ' as entities, and newline, carriage return
// and tab as character references (an attribute keeps them; a literal one is normalised to a
// space). Other control characters are not allowed in XML 1.0 and become '?'.
std::string xml_escape(const std::string& text);

// HTML text and attribute values: & < > " ' as entities (&#39; for the quote, as HTML 4 has no
// &apos;); everything else as it is.
std::string html_escape(const std::string& text);

}  // namespace lb
