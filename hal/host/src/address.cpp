#include "dct/hal_host/address.hpp"

#include <arpa/inet.h>
#include <net/if.h>

#include <charconv>

#include "dct/hal_host/inproc_bus.hpp"
#include "dct/hal_host/socketcan_transport.hpp"

namespace dct::hal_host {

using hal::Status;

namespace {

constexpr std::string_view kSyntax =
    "expected socketcan:IFACE, udp, udp:GROUP:PORT[,ttl=N][,iface=NAME], inproc:NAME or default";
constexpr const char* kDefaultCanInterface = "vcan0";
constexpr int kMaxTtl = 255;
constexpr std::uint32_t kMulticastMask = 0xF0000000U;  // 224.0.0.0/4
constexpr std::uint32_t kMulticastNet = 0xE0000000U;

ParsedAddress Error(std::string_view text, const std::string& why) {
  ParsedAddress r;
  r.error = "CAN address '" + std::string(text) + "': " + why;
  return r;
}

bool ParseUnsigned(std::string_view s, unsigned long max, unsigned long& out) {
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && ptr == end && out <= max;
}

bool IsValidInterfaceName(std::string_view name) {
  if (name.empty() || name.size() >= IFNAMSIZ) return false;
  for (char c : name) {
    if (c == '/' || c == ':' || c == ',' || c == ' ' || c == '\t') return false;
  }
  return true;
}

// Applies ",ttl=N,iface=NAME" options; returns "" or the error text.
std::string ParseUdpOptions(std::string_view opts, UdpOptions& udp) {
  while (!opts.empty()) {
    const std::size_t comma = opts.find(',');
    const std::string_view item = opts.substr(0, comma);
    opts = comma == std::string_view::npos ? std::string_view{} : opts.substr(comma + 1);
    const std::size_t eq = item.find('=');
    const std::string_view key = item.substr(0, eq);
    const std::string_view value =
        eq == std::string_view::npos ? std::string_view{} : item.substr(eq + 1);
    if (key == "ttl") {
      unsigned long ttl = 0;
      if (!ParseUnsigned(value, kMaxTtl, ttl))
        return "ttl must be 0..255, got '" + std::string(value) + "'";
      udp.ttl = static_cast<int>(ttl);
    } else if (key == "iface") {
      if (!IsValidInterfaceName(value)) return "bad interface name '" + std::string(value) + "'";
      udp.interface = std::string(value);
    } else {
      return "unknown udp option '" + std::string(item) + "' (known: ttl=N, iface=NAME)";
    }
  }
  return "";
}

ParsedAddress ParseUdp(std::string_view text, std::string_view rest) {
  ParsedAddress r;
  r.ok = true;
  r.address.kind = TransportKind::kUdp;
  if (rest.empty()) return r;  // "udp": python-can's IPv4 default group and port
  const std::size_t comma = rest.find(',');
  const std::string_view hostport = rest.substr(0, comma);
  const std::size_t colon = hostport.rfind(':');
  if (colon == std::string_view::npos) return Error(text, "expected udp:GROUP:PORT");
  const std::string group(hostport.substr(0, colon));
  in_addr addr{};
  if (inet_pton(AF_INET, group.c_str(), &addr) != 1) {
    return Error(text, "'" + group + "' is not an IPv4 address (IPv6 groups are not supported)");
  }
  if ((ntohl(addr.s_addr) & kMulticastMask) != kMulticastNet) {
    return Error(text, "'" + group + "' is not a multicast group (224.0.0.0/4)");
  }
  unsigned long port = 0;
  const std::string_view port_text = hostport.substr(colon + 1);
  if (!ParseUnsigned(port_text, 65535, port) || port == 0) {
    return Error(text, "port must be 1..65535, got '" + std::string(port_text) + "'");
  }
  r.address.udp.group = group;
  r.address.udp.port = static_cast<std::uint16_t>(port);
  if (comma != std::string_view::npos) {
    const std::string why = ParseUdpOptions(rest.substr(comma + 1), r.address.udp);
    if (!why.empty()) return Error(text, why);
  }
  return r;
}

}  // namespace

std::string Address::ToString() const {
  switch (kind) {
    case TransportKind::kSocketCan:
      return "socketcan:" + interface;
    case TransportKind::kInproc:
      return "inproc:" + bus_name;
    case TransportKind::kUdp: {
      std::string s = "udp:" + udp.group + ":" + std::to_string(udp.port);
      const UdpOptions defaults;
      if (udp.ttl != defaults.ttl) s += ",ttl=" + std::to_string(udp.ttl);
      if (udp.interface != defaults.interface) s += ",iface=" + udp.interface;
      return s;
    }
  }
  return "?";
}

ParsedAddress ParseAddress(std::string_view text) {
  if (text.empty() || text == "default") return ParseAddress(DefaultAddress());
  const std::size_t colon = text.find(':');
  const std::string_view scheme = text.substr(0, colon);
  const std::string_view rest =
      colon == std::string_view::npos ? std::string_view{} : text.substr(colon + 1);
  if (scheme == "udp") {
    if (colon != std::string_view::npos && rest.empty())
      return Error(text, "expected udp:GROUP:PORT");
    return ParseUdp(text, rest);
  }
  if (scheme == "socketcan") {
    if (!IsValidInterfaceName(rest)) {
      return Error(text, "expected socketcan:IFACE with an interface name of 1..15 characters");
    }
    ParsedAddress r;
    r.ok = true;
    r.address.kind = TransportKind::kSocketCan;
    r.address.interface = std::string(rest);
    return r;
  }
  if (scheme == "inproc") {
    if (rest.empty()) return Error(text, "expected inproc:NAME with a non-empty NAME");
    ParsedAddress r;
    r.ok = true;
    r.address.kind = TransportKind::kInproc;
    r.address.bus_name = std::string(rest);
    return r;
  }
  return Error(text, "unknown transport '" + std::string(scheme) + "'; " + std::string(kSyntax));
}

std::string DefaultAddress() {
  if (SocketCanInterfaceExists(kDefaultCanInterface)) {
    return std::string("socketcan:") + kDefaultCanInterface;
  }
  Address udp;
  udp.kind = TransportKind::kUdp;
  return udp.ToString();
}

OpenedTransport OpenTransport(std::string_view address, std::string endpoint_name) {
  OpenedTransport result;
  const ParsedAddress parsed = ParseAddress(address);
  if (!parsed.ok) {
    result.status = Status::kInvalidArgument;
    result.error = parsed.error;
    return result;
  }
  const Address& a = parsed.address;
  switch (a.kind) {
    case TransportKind::kInproc: {
      std::string name = a.ToString();
      if (!endpoint_name.empty()) name += "/" + endpoint_name;
      result.transport = InprocBus::Named(a.bus_name)->Connect(std::move(name));
      return result;
    }
    case TransportKind::kUdp: {
      auto udp = std::make_unique<UdpTransport>(a.udp);
      if (udp->open_status() != Status::kOk) {
        result.status = udp->open_status();
        result.error = udp->last_error();
        return result;
      }
      result.transport = std::move(udp);
      return result;
    }
    case TransportKind::kSocketCan: {
      auto can = std::make_unique<SocketCanTransport>(a.interface);
      if (can->open_status() != Status::kOk) {
        result.status = can->open_status();
        result.error = can->last_error();
        return result;
      }
      result.transport = std::move(can);
      return result;
    }
  }
  result.status = Status::kInvalidArgument;
  result.error = "CAN address '" + std::string(address) + "': unhandled transport";
  return result;
}

}  // namespace dct::hal_host
