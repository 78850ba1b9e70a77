#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Write the seed corpora of the fuzz targets (deterministic; rerun to regenerate):
fuzz/corpus/fuzz_protocol: valid SBUS, CRSF (RC channels, link statistics) and VectorNav frames,
alone, back to back and with garbage; fuzz/corpus/fuzz_api, fuzz/corpus/fuzz_invariance and fuzz/corpus/fuzz_invariance_bounds: seeded random
inputs; fuzz/corpus/fuzz_invariance_truth: the middle of every range, corner attacks picked
whole, and seeded random inputs.
"""
import os
import random
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def pack11(channels):
    bits = 0
    for i, c in enumerate(channels):
        bits |= (c & 0x7FF) << (11 * i)
    return bits.to_bytes(22, "little")


def sbus(channels, flags=0, footer=0):
    return bytes([0x0F]) + pack11(channels) + bytes([flags, footer])


def crc8_dvb_s2(data):
    crc = 0
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0xD5) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc


def crsf_rc(channels):
    body = bytes([0x16]) + pack11(channels)
    return bytes([0xC8, len(body) + 1]) + body + bytes([crc8_dvb_s2(body)])


def crsf_link_statistics(payload):
    body = bytes([0x14]) + bytes(payload)
    return bytes([0xC8, len(body) + 1]) + body + bytes([crc8_dvb_s2(body)])


def crc16_xmodem(data):
    crc = 0
    for b in data:
        crc ^= b << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) & 0xFFFF if crc & 0x8000 else (crc << 1) & 0xFFFF
    return crc


def vn_common(q=(0.0, 0.0, 0.0, 1.0), rate=(0.1, -0.2, 0.3), lla=(34.0, -118.0, 200.0), vel=(1.0, 2.0, -0.5)):
    mask = (1 << 0) | (1 << 4) | (1 << 5) | (1 << 6) | (1 << 7) | (1 << 12)
    payload = struct.pack("<Q", 123456789) + struct.pack("<4f", *q) + struct.pack("<3f", *rate)
    payload += struct.pack("<3d", *lla) + struct.pack("<3f", *vel) + struct.pack("<H", 0x0102)
    body = bytes([0x01]) + struct.pack("<H", mask) + payload
    return bytes([0xFA]) + body + struct.pack(">H", crc16_xmodem(body))


def write(target, name, data):
    d = os.path.join(HERE, "corpus", target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def main():
    rnd = random.Random(2022)
    centre = [992] * 16
    write("fuzz_protocol", "sbus-centre", sbus(centre))
    write("fuzz_protocol", "sbus-failsafe", sbus([172] * 16, flags=0x0C))
    write("fuzz_protocol", "sbus2-footer", sbus([1811] * 16, footer=0x14))
    write("fuzz_protocol", "crsf-rc", crsf_rc(centre))
    link = crsf_link_statistics([45, 52, 100, 9, 1, 5, 3, 61, 98, 0xFB])
    write("fuzz_protocol", "crsf-link-statistics", link)
    # RC and link statistics interleaved, a link statistics frame cut short, one of a wrong length
    write("fuzz_protocol", "crsf-rc-link", b"".join([crsf_rc(centre), link, crsf_rc([172] * 16), link[:7],
                                                     crsf_rc(centre), crsf_link_statistics([1] * 11), link]))
    write("fuzz_protocol", "vn-common", vn_common())
    mixed = b"".join([b"\x00\x0f\x13", sbus(centre), crsf_rc([rnd.randrange(2048) for _ in range(16)]),
                      b"\xfa\x02\xff", vn_common(), sbus(centre)[:12], b"\xff", sbus([rnd.randrange(2048) for _ in range(16)])])
    write("fuzz_protocol", "mixed-stream", mixed)
    for i in range(8):
        write("fuzz_api", f"seed-{i}", bytes(rnd.randrange(256) for _ in range(200)))
        write("fuzz_invariance", f"seed-{i}", bytes(rnd.randrange(256) for _ in range(80)))
    # a head-on approach at full speed toward the +x wall (bytes map linearly to ranges)
    write("fuzz_invariance", "head-on", bytes([200, 128, 128, 0, 0, 0, 255, 128, 128, 128, 128, 128] + [255, 128, 255, 128] * 40))
    # fuzz_invariance_bounds: plant bytes (thrust error, rate lag, linear and quadratic drag, wind
    # speed, azimuth and elevation, the estimator's biases: position, velocity and rate per axis, two
    # tilts; the state age), then the state and the pilot as fuzz_invariance's; its own generator, so that the
    # corpora above do not change
    rb = random.Random(2)
    for i in range(8):
        write("fuzz_invariance_bounds", f"seed-{i}", bytes(rb.randrange(256) for _ in range(120)))
    # the corners: a full-throttle climb into the ceiling, thrust 5 % strong, slowest rate lag,
    # no drag or wind, the oldest state, the estimator's errors at their 3 sigma; and the same
    # sinking to the floor at zero throttle, thrust 5 % weak
    write("fuzz_invariance_bounds", "ceiling-climb",
          bytes([255, 0, 0, 0, 0, 0, 128] + [255, 0, 255] * 3 + [255, 255, 255] + [128, 128, 200, 0, 0, 0, 128, 128, 128, 128, 200, 128] + [255, 128, 128, 128] * 40))
    write("fuzz_invariance_bounds", "floor-sink",
          bytes([0, 0, 0, 0, 0, 0, 128] + [0, 255, 0] * 3 + [0, 0, 255] + [128, 128, 60, 0, 0, 0, 128, 128, 128, 128, 60, 128] + [0, 128, 128, 128] * 40))

    # fuzz_invariance_truth: two bytes pick a base point (attack k of the falsifier's corner
    # attacks, little-endian, modulo their count plus one; the empty input is the middle of every
    # range), then a byte per parameter (0..127 keep the base's, 128..255 set it); its own generator
    write("fuzz_invariance_truth", "middle", b"")
    for k in (0, 3, 9, 50, 120, 200):
        write("fuzz_invariance_truth", f"attack-{k}", bytes([k & 0xFF, k >> 8]))
    rt = random.Random(3)
    for i in range(4):
        write("fuzz_invariance_truth", f"seed-{i}", bytes(rt.randrange(256) for _ in range(48)))


if __name__ == "__main__":
    main()
