#pragma once
// A private network namespace for tests that send multicast: unshare(CLONE_NEWNET) for this
// thread (and every process it spawns), loopback up, and the IPv4 multicast route on lo, as
// `unshare -n; ip link set lo up; ip route add 224.0.0.0/4 dev lo` would. Nothing leaves it.

#include <string>

namespace dct::test {

// Enters the namespace once per process; later calls return the first answer. On failure
// (not root, seccomp, no user namespaces) returns false and sets why to a printable reason.
bool EnterPrivateNetworkNamespace(std::string& why);

}  // namespace dct::test
