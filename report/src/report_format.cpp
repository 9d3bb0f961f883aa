#include <cmath>
#include <cstdio>
#include <lb/report/report_format.hpp>

namespace lb::report {

namespace {
const char kB64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
}

std::string cell(const std::optional<double>& v, int decimals) {
  if (!v || !std::isfinite(*v)) return "\u2013";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, *v);
  return buf;
}

std::string cell(const nlohmann::json& v, int decimals) {
  if (!v.is_number()) return cell(std::optional<double>{}, decimals);
  return cell(std::optional<double>(v.get<double>()), decimals);
}

nlohmann::json at_path(const nlohmann::json& j, std::initializer_list<const char*> keys) {
  const nlohmann::json* p = &j;
  for (const char* k : keys) {
    if (!p->is_object() || !p->contains(k)) return nullptr;
    p = &(*p)[k];
  }
  return *p;
}

std::string base64_encode(const std::string& bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 3; ++k)
      v = (v << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k) out += k <= n ? kB64[(v >> (18 - 6 * k)) & 0x3f] : '=';
  }
  return out;
}

std::optional<std::string> base64_decode(const std::string& text) {
  if (text.size() % 4 != 0) return std::nullopt;
  std::string out;
  for (std::size_t i = 0; i < text.size(); i += 4) {
    std::uint32_t v = 0;
    int pad = 0;
    for (std::size_t k = 0; k < 4; ++k) {
      const char c = text[i + k];
      int d = 0;
      if (c == '=' && i + 4 == text.size() && k >= 2) {
        ++pad;
      } else {
        const char* p = std::char_traits<char>::find(kB64, 64, c);
        if (!p || pad) return std::nullopt;
        d = static_cast<int>(p - kB64);
      }
      v = (v << 6) | static_cast<std::uint32_t>(d);
    }
    for (int k = 0; k < 3 - pad; ++k) out += static_cast<char>((v >> (16 - 8 * k)) & 0xff);
  }
  return out;
}

std::string static_detections_text(const nlohmann::json& statics) {
  std::string out;
  if (statics.is_object())
    for (const auto& [cls, n] : statics.items())
      if (cls != "total" && n.is_number())
        out += (out.empty() ? "" : ", ") + html_escape(cls) + " " + cell(n, 0);
  return out.empty() ? "–" : out;
}

}  // namespace lb::report
