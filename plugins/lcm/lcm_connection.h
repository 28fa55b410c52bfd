#pragma once

// Opening LCM: URL checks with clear errors, and one lcm::LCM per URL in a process, so that
// everything of one process on "memq://" (the in-process provider the tests use) shares one
// queue (docs/lcm.md).

#include <memory>
#include <stdexcept>
#include <string>

namespace lcm {
class LCM;
}

namespace haystack::lcmio {

/// LCM could not be opened at a URL, or the URL is malformed; what() says which and why.
class LcmError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The URL used when none is given: $LCM_DEFAULT_URL, else LCM's multicast group with ttl=0 (the
/// traffic stays on this host).
std::string defaultLcmUrl();

/// "" when `url` is one LCM 1.3.1 can open (udpm://GROUP:PORT with a multicast group and
/// options ttl, recv_buf_size, transmit_only; memq://; file://PATH?mode=r|w|a&speed=..;
/// tcpq://HOST:PORT), else what is wrong with it.
std::string checkLcmUrl(const std::string& url);

/// The process's LCM at `url` ("" for defaultLcmUrl()), opened on first use and shared while
/// anyone holds it. Throws LcmError for a malformed URL or one LCM cannot open (for udpm, the
/// message says how to add the loopback multicast route).
std::shared_ptr<lcm::LCM> openLcm(const std::string& url);

}  // namespace haystack::lcmio
