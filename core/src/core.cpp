#include <unistd.h>

#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/core/types.hpp>

namespace lb {

const char* to_string(ObjectClass c) {
  switch (c) {
    case ObjectClass::kSmallMotor:
      return "small_motor";
    case ObjectClass::kBigMotor:
      return "big_motor";
    case ObjectClass::kNonMotor:
      return "non_motor";
    case ObjectClass::kPedestrian:
      return "pedestrian";
    default:
      return "unknown";
  }
}

static std::string format_config_error(const std::string& file, int line, const std::string& field,
                                       const std::string& what) {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  if (!field.empty()) s += ": field '" + field + "'";
  return s + ": " + what;
}

ConfigError::ConfigError(const std::string& file, int line, const std::string& field,
                         const std::string& what)
    : std::runtime_error(format_config_error(file, line, field, what)),
      file_(file),
      line_(line),
      field_(field) {}

static std::filesystem::path temp_name(const std::filesystem::path& path) {
  return path.parent_path() /
         ("." + path.filename().string() + ".tmp" + std::to_string(::getpid()));
}

AtomicOfstream::AtomicOfstream(std::filesystem::path path, bool binary)
    : path_(std::move(path)), tmp_(temp_name(path_)) {
  out_.open(tmp_, binary ? std::ios::out | std::ios::binary | std::ios::trunc
                         : std::ios::out | std::ios::trunc);
  if (!out_) throw RuntimeError("cannot write " + path_.string() + ": folder not writable");
}

AtomicOfstream::~AtomicOfstream() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void AtomicOfstream::commit() {
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok || out_.fail()) {
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
    throw RuntimeError("cannot write " + path_.string() + ": write failed (disk full?)");
  }
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) throw RuntimeError("cannot rename into " + path_.string() + ": " + ec.message());
  committed_ = true;
}

void write_file_atomic(const std::filesystem::path& path, const std::string& contents) {
  AtomicOfstream f(path, true);
  f.stream().write(contents.data(), static_cast<std::streamsize>(contents.size()));
  f.commit();
}

}  // namespace lb
