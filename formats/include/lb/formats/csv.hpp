#pragma once
// Splitting delimited text: CSV lines (RFC 4180 quoting, the run folder's files and users'
// detections) and plain separated fields (NMEA sentences, which have no quoting).
#include <string>
#include <string_view>
#include <vector>

namespace lb {

// One CSV line's fields: double quotes group (a quoted field may hold commas, and "" is a
// quote), carriage returns are dropped (files written on Windows). "" gives one empty field;
// "a," gives two.
std::vector<std::string> split_csv_line(std::string_view line);

// A field as CSV writes it: as it is, or in double quotes (quotes doubled) when it holds a
// comma, a quote or a line break; split_csv_line reads it back.
std::string csv_field(const std::string& text);

// `text` cut at every `sep`, nothing else interpreted: "" gives one empty field.
std::vector<std::string> split_fields(std::string_view text, char sep);

}  // namespace lb
