// The one CAN address syntax: what parses, what it means, and the message for what does not.
#include <gtest/gtest.h>

#include <string>

#include "dct/hal_host/address.hpp"
#include "dct/hal_host/socketcan_transport.hpp"

namespace dct::hal_host {

using hal::Status;
namespace {

TEST(Address, Forms) {
  ParsedAddress a = ParseAddress("socketcan:vcan0");
  ASSERT_TRUE(a.ok) << a.error;
  EXPECT_EQ(a.address.kind, TransportKind::kSocketCan);
  EXPECT_EQ(a.address.interface, "vcan0");

  a = ParseAddress("udp");
  ASSERT_TRUE(a.ok) << a.error;
  EXPECT_EQ(a.address.kind, TransportKind::kUdp);
  EXPECT_EQ(a.address.udp.group, "239.74.163.2");
  EXPECT_EQ(a.address.udp.port, 43113);
  EXPECT_EQ(a.address.udp.ttl, 0);
  EXPECT_EQ(a.address.udp.interface, "lo");
  EXPECT_EQ(a.address.ToString(), "udp:239.74.163.2:43113");

  a = ParseAddress("udp:239.1.2.3:5000,ttl=1,iface=eth0");
  ASSERT_TRUE(a.ok) << a.error;
  EXPECT_EQ(a.address.udp.group, "239.1.2.3");
  EXPECT_EQ(a.address.udp.port, 5000);
  EXPECT_EQ(a.address.udp.ttl, 1);
  EXPECT_EQ(a.address.udp.interface, "eth0");
  EXPECT_EQ(a.address.ToString(), "udp:239.1.2.3:5000,ttl=1,iface=eth0");
  EXPECT_EQ(ParseAddress(a.address.ToString()).address.ToString(), a.address.ToString());

  a = ParseAddress("inproc:sil");
  ASSERT_TRUE(a.ok) << a.error;
  EXPECT_EQ(a.address.kind, TransportKind::kInproc);
  EXPECT_EQ(a.address.bus_name, "sil");
}

void ExpectError(const std::string& text, const std::string& fragment) {
  const ParsedAddress a = ParseAddress(text);
  EXPECT_FALSE(a.ok) << text;
  EXPECT_NE(a.error.find(fragment), std::string::npos) << text << " -> " << a.error;
  EXPECT_NE(a.error.find(text), std::string::npos) << "the message names the address";
}

TEST(Address, ErrorsNameWhatIsWrong) {
  ExpectError("can0", "unknown transport 'can0'");
  ExpectError("tcp:1.2.3.4:5", "unknown transport 'tcp'");
  ExpectError("socketcan:", "interface name");
  ExpectError("socketcan:averyveryverylongname", "interface name");
  ExpectError("udp:", "expected udp:GROUP:PORT");
  ExpectError("udp:239.1.1.1", "expected udp:GROUP:PORT");
  ExpectError("udp:239.1.1.1:", "port must be 1..65535");
  ExpectError("udp:239.1.1.1:0", "port must be 1..65535");
  ExpectError("udp:239.1.1.1:70000", "port must be 1..65535");
  ExpectError("udp:239.1.1.1:12x", "port must be 1..65535");
  ExpectError("udp:10.0.0.1:5000", "not a multicast group");
  ExpectError("udp:ff02::1:5000", "not an IPv4 address");
  ExpectError("udp:239.1.1.1:5000,ttl=300", "ttl must be 0..255");
  ExpectError("udp:239.1.1.1:5000,hops=1", "unknown udp option 'hops=1'");
  ExpectError("inproc:", "non-empty NAME");
}

TEST(Address, DefaultResolvesToSocketCanOnlyWhenVcan0Exists) {
  const std::string def = DefaultAddress();
  if (SocketCanInterfaceExists("vcan0")) {
    EXPECT_EQ(def, "socketcan:vcan0");
  } else {
    EXPECT_EQ(def, "udp:239.74.163.2:43113");
  }
  EXPECT_EQ(ParseAddress("default").address.ToString(), def);
  EXPECT_EQ(ParseAddress("").address.ToString(), def);
}

TEST(Address, OpenReportsParseErrorsAndMissingInterfaces) {
  OpenedTransport t = OpenTransport("bogus:1");
  EXPECT_EQ(t.transport, nullptr);
  EXPECT_EQ(t.status, Status::kInvalidArgument);
  EXPECT_NE(t.error.find("unknown transport"), std::string::npos);

  t = OpenTransport("socketcan:dctnosuch0");
  EXPECT_EQ(t.transport, nullptr);
  EXPECT_TRUE(t.status == Status::kUnavailable || t.status == Status::kNotFound);
  EXPECT_NE(t.error.find("socketcan:dctnosuch0"), std::string::npos) << t.error;

  t = OpenTransport("udp:239.74.163.2:43113,iface=dctnosuch0");
  EXPECT_EQ(t.transport, nullptr);
  EXPECT_EQ(t.status, Status::kNotFound);
  EXPECT_NE(t.error.find("'dctnosuch0' does not exist"), std::string::npos) << t.error;
}

}  // namespace
}  // namespace dct::hal_host
