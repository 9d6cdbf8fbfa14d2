// Command-line helpers shared by wam-sim (cli.h) and wam-ctrl (ctrl_app.h): strict value
// parsers, interface names, the output directory. No simulator in here: wam-ctrl links it alone.
#pragma once

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>

#include "wam/core/types.h"

namespace wam::sim {

using Vec4d = Vec<double, 4>;

// Creates the output directory and checks that a file can be written in it; false with *error.
bool prepare_output_dir(const std::filesystem::path& dir, std::string* error);

// For an option that takes a value: args[i] must be one of `with_value` and a value must
// follow; then i moves to the value. False with *error naming the option otherwise.
bool next_value(const std::vector<std::string>& args, std::size_t& i, std::initializer_list<const char*> with_value,
                std::string* error);
// A network interface name as Linux takes it: 1–15 characters, no '/', white space or quotes.
bool valid_iface_name(const std::string& s);

// Strict parsers for option values: the whole string, finite numbers only.
bool to_double(const std::string& s, double* v);
bool to_u64(const std::string& s, std::uint64_t* v);
bool to_int(const std::string& s, int* v);  // 0 … 1e9
bool to_vec4(const std::string& s, Vec4d* v);  // "x" (every joint) or "a,b,c,d"

}  // namespace wam::sim
