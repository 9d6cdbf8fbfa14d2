// wam-urdf: writes the WAM-4's URDF from wam4_params.h (wam/sim/urdf.h).
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "wam/sim/urdf.h"

namespace {

const char* const kUsage = R"(Usage: wam-urdf [--out FILE] [--prefix NAME]

Writes the 4-DOF WAM's URDF, generated from the core's model (wam4_params.h): barrett_model's
joint and link names, the tool point as PREFIX/tool_link, the reflected rotor inertia the links
do not carry stated in <wam:transmission>. The committed copy is host_sim/urdf/wam4.urdf.

  --out FILE     write to FILE (default: standard output)
  --prefix NAME  the names' prefix (default wam: wam/base_yaw_joint, ...); letters, digits,
                 '_' and inner '/'
  -h, --help     this text

Exit status: 0 written, 1 FILE could not be written, 2 bad usage.
)";

int usage_error(const std::string& why) {
  std::cerr << "wam-urdf: " << why << "\nTry 'wam-urdf --help'.\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  wam::sim::UrdfOptions o;
  std::string out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-h" || a == "--help") {
      std::cout << kUsage;
      return 0;
    }
    if (a == "--out" || a == "--prefix") {
      if (i + 1 >= args.size() || args[i + 1].empty()) return usage_error(a + " needs a value");
      (a == "--out" ? out : o.prefix) = args[++i];
      continue;
    }
    return usage_error("unknown option '" + a + "'");
  }
  if (!wam::sim::valid_urdf_prefix(o.prefix))
    return usage_error("bad --prefix '" + o.prefix + "' (letters, digits, '_' and inner '/')");
  const std::string text = wam::sim::wam4_urdf(o);
  if (out.empty()) {
    std::cout << text;
    return std::cout ? 0 : 1;
  }
  std::ofstream f(out, std::ios::binary);
  f << text;
  f.close();
  if (!f) {
    std::cerr << "wam-urdf: cannot write " << out << "\n";
    return 1;
  }
  return 0;
}
