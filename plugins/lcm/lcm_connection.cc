#include "plugins/lcm/lcm_connection.h"

#include <cstdlib>
#include <map>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>

#include <lcm/lcm-cpp.hpp>

namespace haystack::lcmio {

namespace {

/// Splits "a=1&b=2" into pairs; false when an option has no '='.
bool parseOptions(const std::string& text, std::map<std::string, std::string>& out,
                  std::string& problem) {
  std::istringstream in(text);
  std::string item;
  while (std::getline(in, item, '&')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      problem = "option \"" + item + "\" is not NAME=VALUE";
      return false;
    }
    out[item.substr(0, eq)] = item.substr(eq + 1);
  }
  return true;
}

bool isUnsigned(const std::string& s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos && s.size() < 10;
}

}  // namespace

std::string defaultLcmUrl() {
  const char* env = std::getenv("LCM_DEFAULT_URL");
  if (env && *env) return env;
  return "udpm://239.255.76.67:7667?ttl=0";
}

std::string checkLcmUrl(const std::string& url) {
  const auto sep = url.find("://");
  if (sep == std::string::npos || sep == 0)
    return "expected PROVIDER://NETWORK[?OPTIONS], e.g. udpm://239.255.76.67:7667?ttl=0";
  const std::string provider = url.substr(0, sep);
  std::string rest = url.substr(sep + 3), query;
  if (const auto q = rest.find('?'); q != std::string::npos) {
    query = rest.substr(q + 1);
    rest = rest.substr(0, q);
  }
  std::map<std::string, std::string> options;
  std::string problem;
  if (!query.empty() && !parseOptions(query, options, problem)) return problem;
  auto unknown = [&](const std::set<std::string>& known) -> std::string {
    for (const auto& [name, value] : options)
      if (!known.count(name)) return "unknown option \"" + name + "\" for " + provider + "://";
    return "";
  };
  if (provider == "udpm") {
    static const std::regex kGroup(R"(^(\d{1,3})\.(\d{1,3})\.(\d{1,3})\.(\d{1,3}):(\d{1,5})$)");
    std::smatch m;
    if (!std::regex_match(rest, m, kGroup))
      return "expected udpm://GROUP:PORT with a multicast group, e.g. 239.255.76.67:7667";
    for (int i = 1; i <= 4; ++i)
      if (std::stoi(m[i]) > 255) return "\"" + rest + "\" is not an IPv4 address";
    const int first = std::stoi(m[1]);
    if (first < 224 || first > 239)
      return "\"" + m[1].str() + "." + m[2].str() + "." + m[3].str() + "." + m[4].str() +
             "\" is not a multicast group (224.0.0.0 to 239.255.255.255)";
    const int port = std::stoi(m[5]);
    if (port < 1 || port > 65535) return "port " + m[5].str() + " is not in 1..65535";
    if (auto u = unknown({"ttl", "recv_buf_size", "transmit_only"}); !u.empty()) return u;
    if (options.count("ttl") && (!isUnsigned(options["ttl"]) || std::stoi(options["ttl"]) > 255))
      return "ttl \"" + options["ttl"] + "\" is not in 0..255";
    if (options.count("recv_buf_size") && !isUnsigned(options["recv_buf_size"]))
      return "recv_buf_size \"" + options["recv_buf_size"] + "\" is not a byte count";
    if (options.count("transmit_only") && options["transmit_only"] != "true" &&
        options["transmit_only"] != "false")
      return "transmit_only \"" + options["transmit_only"] + "\" is not true or false";
    return "";
  }
  if (provider == "memq") {
    if (!rest.empty()) return "memq:// takes no network address";
    return unknown({});
  }
  if (provider == "file") {
    if (rest.empty()) return "expected file://PATH";
    if (auto u = unknown({"mode", "speed", "start_timestamp"}); !u.empty()) return u;
    if (options.count("mode") && options["mode"] != "r" && options["mode"] != "w" &&
        options["mode"] != "a")
      return "mode \"" + options["mode"] + "\" is not r, w or a";
    return "";
  }
  if (provider == "tcpq") {
    static const std::regex kHost(R"(^[A-Za-z0-9.\-]+(:\d{1,5})?$)");
    if (!std::regex_match(rest, kHost)) return "expected tcpq://HOST[:PORT]";
    return unknown({});
  }
  return "unknown provider \"" + provider + "\" (LCM 1.3.1 has udpm, memq, file, tcpq)";
}

std::shared_ptr<lcm::LCM> openLcm(const std::string& requested) {
  const std::string url = requested.empty() ? defaultLcmUrl() : requested;
  if (const std::string problem = checkLcmUrl(url); !problem.empty())
    throw LcmError("malformed LCM URL \"" + url + "\": " + problem);
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<lcm::LCM>> open;
  std::lock_guard<std::mutex> lock(mutex);
  if (auto existing = open[url].lock()) return existing;
  auto lcm = std::make_shared<lcm::LCM>(url);
  if (!lcm->good()) {
    std::string why = "LCM cannot open \"" + url + "\"";
    if (url.rfind("udpm://", 0) == 0)
      why +=
          ": no route for multicast? On a host without a default route: `ip link set lo "
          "multicast on; ip route add 224.0.0.0/4 dev lo` (as root)";
    throw LcmError(why);
  }
  open[url] = lcm;
  return lcm;
}

}  // namespace haystack::lcmio
