// The command-line targets' input: the arguments (without the program name), separated by NUL
// bytes, as the kernel hands them to main() (an argument can hold any byte but NUL); and the
// check both share: a parse that fails says why, one that succeeds passes the target's checks,
// and the same arguments parse the same way again.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_support.h"

namespace wam::fuzz {

inline std::vector<std::string> split_args(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args;
  std::string cur;
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == 0) {
      args.push_back(cur);
      cur.clear();
    } else {
      cur += static_cast<char>(data[i]);
    }
  }
  if (!cur.empty()) args.push_back(cur);
  return args;
}

// parse(args, Options*, std::string*) → bool; check_ok(const Options&) for a parse that
// succeeded without --help.
template <typename Options, typename Parse, typename Check>
void check_cli(const std::uint8_t* data, std::size_t size, Parse parse, Check check_ok) {
  const std::vector<std::string> args = split_args(data, size);
  Options o;
  std::string error;
  const bool ok = parse(args, &o, &error);
  if (!ok) {
    WAM_FUZZ_CHECK(!error.empty());
  } else if (!o.help) {
    check_ok(o);
  }
  Options again;
  std::string error2;
  WAM_FUZZ_CHECK(parse(args, &again, &error2) == ok && error2 == error);
}

}  // namespace wam::fuzz
