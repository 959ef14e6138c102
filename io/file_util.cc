#include "io/file_util.h"

#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include "core/error.h"

namespace pbd {

std::string ReadFileBytes(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw InputError("cannot read " + path.string() + ": no such file");
  }
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError("cannot read " + path.string() + ": is a directory, expected a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read " + path.string() + ": " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError("cannot read " + path.string() + ": read failed");
  return ss.str();
}

void WriteFileAtomic(const std::filesystem::path& path, const std::string& contents) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (f == nullptr) {
      throw InputError("cannot write " + tmp.string() + ": " + std::strerror(errno));
    }
    const bool ok = std::fwrite(contents.data(), 1, contents.size(), f) == contents.size() &&
                    std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;  // on disk before the rename
    const bool closed = std::fclose(f) == 0;
    if (!ok || !closed) {
      std::filesystem::remove(tmp);
      throw InputError("cannot write " + tmp.string() + ": write failed");
    }
  }
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) {
    std::filesystem::copy_file(path, path.string() + ".bak",
                               std::filesystem::copy_options::overwrite_existing, ec);
    if (ec) throw InputError("cannot keep backup " + path.string() + ".bak: " + ec.message());
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw InputError("cannot write " + path.string() + ": " + ec.message());
}

std::string AsciiLower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string LowerExtension(const std::filesystem::path& path) { return AsciiLower(path.extension().string()); }

std::filesystem::path ResolveRelative(const std::filesystem::path& base_dir,
                                      const std::filesystem::path& relative) {
  if (relative.is_absolute()) return relative.lexically_normal();
  return (base_dir / relative).lexically_normal();
}

std::string MakeSafeFileStem(std::string_view name) {
  std::string stem(name);
  for (char& ch : stem) {
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_' && ch != '-') ch = '_';
  }
  return stem.empty() ? std::string("_") : stem;
}

}  // namespace pbd
