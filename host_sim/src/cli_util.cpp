// The command-line helpers both programs use (cli_util.h).
#include "wam/sim/cli_util.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace wam::sim {

// Creates the directory and checks that a file can be written in it.
bool prepare_output_dir(const std::filesystem::path& dir, std::string* error) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    *error = "cannot create output directory '" + dir.string() + "'" + (ec ? ": " + ec.message() : "");
    return false;
  }
  const std::filesystem::path probe = dir / ".wam-write-test";
  {
    std::ofstream f(probe);
    if (!f) {
      *error = "output directory '" + dir.string() + "' is not writable";
      return false;
    }
  }
  std::filesystem::remove(probe, ec);
  return true;
}

bool next_value(const std::vector<std::string>& args, std::size_t& i, std::initializer_list<const char*> with_value,
                std::string* error) {
  const std::string& a = args[i];
  bool known = false;
  for (const char* k : with_value) known = known || a == k;
  if (!known) {
    if (error) *error = "unknown option '" + a + "'";
    return false;
  }
  if (i + 1 >= args.size()) {
    if (error) *error = "option '" + a + "' needs a value";
    return false;
  }
  ++i;
  return true;
}

bool valid_iface_name(const std::string& s) {
  return !s.empty() && s.size() < 16 && s.find_first_of("/ \t\n\"\\'") == std::string::npos;
}

bool to_double(const std::string& s, double* v) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double d = std::strtod(s.c_str(), &end);
  if (errno != 0 || end != s.c_str() + s.size() || !std::isfinite(d)) return false;
  *v = d;
  return true;
}

bool to_u64(const std::string& s, std::uint64_t* v) {
  if (s.empty() || s[0] == '-' || s[0] == '+') return false;
  errno = 0;
  char* end = nullptr;
  const unsigned long long u = std::strtoull(s.c_str(), &end, 10);
  if (errno != 0 || end != s.c_str() + s.size()) return false;
  *v = u;
  return true;
}

bool to_int(const std::string& s, int* v) {
  std::uint64_t u = 0;
  if (!to_u64(s, &u) || u > 1000000000ull) return false;
  *v = static_cast<int>(u);
  return true;
}

// "x" (every joint) or "a,b,c,d".
bool to_vec4(const std::string& s, Vec4d* v) {
  std::vector<std::string> parts;
  std::string cur;
  for (char ch : s) {
    if (ch == ',') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  parts.push_back(cur);
  if (parts.size() != 1 && parts.size() != 4) return false;
  for (int i = 0; i < 4; ++i) {
    double d = 0.0;
    if (!to_double(parts[parts.size() == 1 ? 0 : static_cast<std::size_t>(i)], &d)) return false;
    (*v)(i) = d;
  }
  return true;
}

}  // namespace wam::sim
