"""AUTOSAR E2E profile 01 as the catalogue uses it (dct/can/e2e.hpp, docs/can-bus.md), for the
Python tests that check or forge protected frames: CRC-8 SAE J1850 (polynomial 0x1D, start
0x00, no final XOR) over the data ID's low and high byte (data ID mode "both") and then the
payload after the CRC byte; the 4-bit counter in the low nibble of byte 1."""


def crc8_j1850(data, crc=0x00):
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc


def e2e_crc(data_id, payload):
    """The CRC byte (payload[0]) of a classic frame's payload."""
    crc = crc8_j1850(bytes([data_id & 0xFF, data_id >> 8]))
    return crc8_j1850(bytes(payload[1:]), crc)


def e2e_protect(data_id, payload, counter):
    """The payload with `counter` and the CRC that goes with it."""
    p = bytearray(payload)
    p[1] = (p[1] & 0xF0) | counter
    p[0] = e2e_crc(data_id, p)
    return bytes(p)
