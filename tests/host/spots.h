#pragma once
// What `beckon spot --json` writes: one JSON line per spot, then a summary line; and the
// {"stream": ...} report a --stream run ends its stderr with.
#include <doctest/doctest.h>

#include <cstddef>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace beckon::test {

/// The spot lines (without the summary) and the summary object.
struct Spots {
  std::vector<nlohmann::json> spots;
  nlohmann::json summary;
};

inline Spots ParseSpots(const std::string& out) {
  Spots s;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    const nlohmann::json j = nlohmann::json::parse(line);
    if (j.contains("summary")) {
      s.summary = j["summary"];
    } else {
      s.spots.push_back(j);
    }
  }
  return s;
}

/// The last {"stream": ...} line of a run's stderr, its "stream" object.
inline nlohmann::json StreamReport(const std::string& err) {
  const std::size_t at = err.rfind("{\"stream\":");
  REQUIRE(at != std::string::npos);
  return nlohmann::json::parse(err.substr(at, err.find('\n', at) - at))["stream"];
}

/// The same spots, one by one: accepted, nearest distance and node (their times may lie on
/// another clock).
inline void CheckSameSpots(const Spots& got, const Spots& want) {
  REQUIRE(got.spots.size() == want.spots.size());
  for (std::size_t i = 0; i < want.spots.size(); ++i) {
    CHECK(got.spots[i]["accepted"] == want.spots[i]["accepted"]);
    CHECK(got.spots[i]["distance"] == want.spots[i]["distance"]);
    CHECK(got.spots[i]["node"] == want.spots[i]["node"]);
  }
}

}  // namespace beckon::test
