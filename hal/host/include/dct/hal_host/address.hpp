#pragma once
// The one CAN address syntax of every command line in the project:
//
//   socketcan:IFACE                  Linux CAN_RAW on IFACE (e.g. socketcan:vcan0)
//   udp                              python-can udp_multicast bus, 239.74.163.2:43113
//   udp:GROUP:PORT                   same on another IPv4 group / port
//   udp:GROUP:PORT,ttl=N,iface=NAME  options (defaults ttl=0, iface=lo: host-local)
//   inproc:NAME                      in-process bus NAME (endpoints of one process)
//   default (or empty)               socketcan:vcan0 if AF_CAN works and vcan0 exists,
//                                    otherwise udp
//
// Errors name what is wrong, e.g. "udp address 'udp:239.1.1.1': expected udp:GROUP:PORT".

#include <memory>
#include <string>
#include <string_view>

#include "dct/hal_host/transport.hpp"
#include "dct/hal_host/udp_transport.hpp"

namespace dct::hal_host {

enum class TransportKind : std::uint8_t { kSocketCan, kUdp, kInproc };

struct Address {
  TransportKind kind = TransportKind::kUdp;
  std::string interface;  // socketcan
  UdpOptions udp;         // udp
  std::string bus_name;   // inproc

  // Canonical text, parseable again: "socketcan:vcan0", "udp:239.74.163.2:43113", ...
  [[nodiscard]] std::string ToString() const;
};

struct ParsedAddress {
  bool ok = false;
  Address address;
  std::string error;  // set when !ok
};

[[nodiscard]] ParsedAddress ParseAddress(std::string_view text);

// "socketcan:vcan0" when AF_CAN works here and vcan0 exists, otherwise "udp:239.74.163.2:43113".
[[nodiscard]] std::string DefaultAddress();

struct OpenedTransport {
  std::unique_ptr<CanTransport> transport;  // null on failure
  hal::Status status = hal::Status::kOk;
  std::string error;  // names the address and the cause on failure
};

// Parses (resolving "default"/"") and opens. `endpoint_name` only names inproc endpoints.
[[nodiscard]] OpenedTransport OpenTransport(std::string_view address,
                                            std::string endpoint_name = "");

}  // namespace dct::hal_host
