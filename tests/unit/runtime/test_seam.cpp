// The seam to the middleware holds: outside the middlewares' folders
// (runtime/transport/cyclone/, runtime/transport/fastdds/), the IDL and their own tests, no
// source file includes a middleware's headers, calls its API or names a
// generated type.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

bool in_the_middleware(const fs::path& relative) {
  const std::string p = relative.generic_string();
  return p.starts_with("runtime/transport/cyclone/") || p.starts_with("runtime/transport/fastdds/") ||
         p.starts_with("idl/") || p.starts_with("tests/unit/runtime/cyclone/") ||
         p.starts_with("tests/unit/runtime/fastdds/");
}

TEST(Seam, NoSourceOutsideTheMiddlewaresNamesOne) {
  const fs::path root = BARSIM_SOURCE_DIR;
  // Cyclone's C API and generated types; Fast DDS's namespaces, headers and generated types.
  const std::regex named(R"(\bbarsim_msg_|\bdds_[a-z]|\bDDS_[A-Z]+_|[<"]dds/|\beprosima\b|[<"]fast(dds|rtps|cdr)/|)"
                         R"(\bbarsim::msg::|PubSubTypes\.h)");
  std::vector<std::string> offenders;
  std::size_t scanned = 0;
  for (const char* dir : {"core", "runtime", "plant", "supervisor", "recorder", "bridge", "uav_agent", "tools",
                          "examples", "tests", "bench"}) {
    if (!fs::exists(root / dir)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(root / dir)) {
      const std::string ext = entry.path().extension().string();
      if (!entry.is_regular_file() || (ext != ".cpp" && ext != ".hpp")) continue;
      const fs::path relative = fs::relative(entry.path(), root);
      if (in_the_middleware(relative)) continue;
      ++scanned;
      std::ifstream in(entry.path());
      int number = 0;
      for (std::string line; std::getline(in, line);) {
        ++number;
        if (std::regex_search(line, named))
          offenders.push_back(relative.generic_string() + ":" + std::to_string(number) + ": " + line);
      }
    }
  }
  EXPECT_GT(scanned, 100u) << "the source tree was not found at " << root;
  std::ostringstream listed;
  for (const std::string& o : offenders) listed << "\n  " << o;
  EXPECT_TRUE(offenders.empty()) << "a middleware named outside its folder:" << listed.str();
}

}  // namespace
