#!/usr/bin/env python3
"""Independent ScienceMode2 client: checks `fesctl emulate rehastim2 --motomed` against
the protocol text (HASOMED "ScienceMode2 - Description and Protocol" v1.24 as digested in
docs: framing, stuffing, CRC-8, packet numbers, command table, result codes, timing).

Written from the protocol text only, without the project's codec, driver or emulator
sources, so that a misreading shared by our two ends shows up here. Python 3 standard
library only.

Usage: sm2_independent_client_test.py <path to fesctl>
Prints one line per check and "N passed, M failed" last; exits 1 on any failure.

Readings taken where the text leaves room (each is a check below, so a device that reads
the text differently is reported, not silently accepted):
  * Stuffing applies to every byte after the fixed header escapes, packet number and
    command id included (the text: "every byte in the packet body"); special bytes are
    0xF0, 0x0F, 0x81 only. 0x0A and 0x55 are sent unescaped.
  * Checksum (CRC-8, poly 0x07, init 0, unreflected) and length are over the stuffed
    bytes from the packet number to the end of the command data.
  * Multi-byte fields are MSB first (what every table in the text shows), signed fields
    two's complement; result codes are signed bytes (-2 = 0xFE).
  * Every Ack echoes the packet number of the command it answers. UnknownCommand's one
    data byte is the unknown id; its packet number is not checked (the text is silent).
  * The device's own counter (Init, ActualValues) advances by one per unsolicited packet;
    it is checked only within one connection (the text says nothing about a restart).
  * Watchdog has no answer. "Silence longer than 1200 ms" is an expiry; the device must
    not expire earlier than 1200 ms after our last packet, and it answers with Init.
  * After an expiry the device is back in start mode for stimulation and MOTOmed.
  * A frame with a checksum or length mismatch is answered (§5.2 "length/CRC errors ->
    Ack with transfer error") with the Ack of the command id it carries, result -1, echoing
    its packet number. A query with too many parameters (-2 covers "too many/too few
    parameters") gets its own Ack with result -2 and, result being non-zero, no mode byte.
  * A partial frame cut off by a new start byte is dropped without an answer.
  * Device statistics (fesctl's --json, not part of the protocol): frames_received counts
    every well-formed frame we sent, receive_errors every corrupted or cut-off frame we
    sent, acks_sent every Ack (odd ids 11..87, not UnknownCommand), errors_answered every
    Ack with a non-zero result, handshakes every accepted InitAck.
"""

import json
import os
import select
import subprocess
import sys
import tempfile
import termios
import time

# ---- protocol constants (protocol text §1.2-§1.4, §1.8, §1.10) -------------------------
START, STOP, STUFF, STUFF_KEY = 0xF0, 0x0F, 0x81, 0x55
SPECIAL = (START, STOP, STUFF)

INIT, INIT_ACK, UNKNOWN_COMMAND, WATCHDOG = 1, 2, 3, 4
GET_STIM_MODE, GET_STIM_MODE_ACK = 10, 11
GET_MOTOMED_MODE, GET_MOTOMED_MODE_ACK = 12, 13
INIT_CLM, INIT_CLM_ACK = 30, 31
START_CLM, START_CLM_ACK = 32, 33
STOP_CLM, STOP_CLM_ACK = 34, 35
SINGLE_PULSE, SINGLE_PULSE_ACK = 36, 37
ACTUAL_VALUES = 60
UNSOLICITED = (INIT, 38, 58, ACTUAL_VALUES, 89, 90)

OK, TRANSFER_ERROR, PARAMETER_ERROR, WRONG_MODE = 0, -1, -2, -3

INIT_REPETITION_S = 0.5
WATCHDOG_TIMEOUT_S = 1.2
ACTUAL_VALUES_INTERVAL_S = 0.020
EMULATOR_DURATION_S = 8.0
REPLY_TIMEOUT_S = 1.0   # generous: the text's MaxResponseTime is 100 ms; CI runs loaded


def crc8(data):
    """CRC-8, polynomial x^8+x^2+x+1 (0x07), init 0, no reflection, no final XOR."""
    crc = 0
    for byte in data:
        crc ^= byte
        for _ in range(8):
            crc = ((crc << 1) ^ 0x07) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc


def stuff(data):
    out = bytearray()
    for byte in data:
        if byte in SPECIAL:
            out += bytes((STUFF, byte ^ STUFF_KEY))
        else:
            out.append(byte)
    return bytes(out)


def unstuff(data):
    out = bytearray()
    escaped = False
    for byte in data:
        if escaped:
            out.append(byte ^ STUFF_KEY)
            escaped = False
        elif byte == STUFF:
            escaped = True
        else:
            out.append(byte)
    if escaped:
        raise ValueError("frame ends inside an escape")
    return bytes(out)


def encode(packet_number, command, data=b""):
    body = stuff(bytes((packet_number, command)) + bytes(data))
    return bytes((START, STUFF, crc8(body) ^ STUFF_KEY, STUFF, len(body) ^ STUFF_KEY)) + body + \
        bytes((STOP,))


def signed8(byte):
    return byte - 256 if byte >= 128 else byte


def u8(result):
    """Signed result code -> its byte on the wire (-2 -> 0xFE)."""
    return result & 0xFF


class Frame:
    def __init__(self, t, packet_number, command, data, raw):
        self.t, self.packet_number, self.command, self.data, self.raw = \
            t, packet_number, command, data, raw

    def result(self):
        return signed8(self.data[0]) if self.data else None


class Decoder:
    """Start byte opens a frame (a second start discards the partial one), stop closes it;
    header escapes, length and CRC are verified on the stuffed body."""

    def __init__(self):
        self.buffer = None
        self.escaped = False
        self.errors = []

    def feed(self, t, chunk):
        frames = []
        for byte in chunk:
            if self.buffer is not None and self.escaped:
                # The byte after 0x81 is escaped content, never a delimiter: the header's
                # checksum is always sent as 81, crc^0x55, which is F0 for crc 0xA5 and 0F
                # for crc 0x5A (data bytes, stuffed, never produce F0/0F after 81).
                self.buffer.append(byte)
                self.escaped = False
            elif byte == START:
                if self.buffer:
                    self.errors.append("start byte inside a frame: %s" % self.buffer.hex(" "))
                self.buffer = bytearray()
                self.escaped = False
            elif self.buffer is None:
                self.errors.append("byte 0x%02X outside a frame" % byte)
            elif byte == STOP:
                frame = self._close(t, bytes(self.buffer))
                self.buffer = None
                if frame:
                    frames.append(frame)
            else:
                self.buffer.append(byte)
                self.escaped = byte == STUFF
        return frames

    def _close(self, t, raw):
        where = "F0 " + raw.hex(" ") + " 0F"
        if len(raw) < 6 or raw[0] != STUFF or raw[2] != STUFF:
            self.errors.append("bad header: " + where)
            return None
        checksum, length, body = raw[1] ^ STUFF_KEY, raw[3] ^ STUFF_KEY, raw[4:]
        if length != len(body):
            self.errors.append("length %d but %d stuffed bytes: %s" % (length, len(body), where))
            return None
        if checksum != crc8(body):
            self.errors.append("CRC 0x%02X, computed 0x%02X: %s" % (checksum, crc8(body), where))
            return None
        try:
            plain = unstuff(body)
        except ValueError as error:
            self.errors.append("%s: %s" % (error, where))
            return None
        if len(plain) < 2:
            self.errors.append("no command id: " + where)
            return None
        return Frame(t, plain[0], plain[1], plain[2:], bytes((START,)) + raw + bytes((STOP,)))


class Checks:
    def __init__(self):
        self.passed = 0
        self.failed = 0

    def check(self, condition, name, detail=""):
        if condition:
            self.passed += 1
            print("PASS %s%s" % (name, (" (" + detail + ")") if detail else ""))
        else:
            self.failed += 1
            print("FAIL %s%s" % (name, (": " + detail) if detail else ""))
        sys.stdout.flush()
        return bool(condition)

    def equal(self, actual, expected, name):
        return self.check(actual == expected, name,
                          "got %r" % (actual,) if actual == expected else
                          "got %r, expected %r" % (actual, expected))


class Link:
    """The client's end of the emulated serial port plus the bookkeeping the final
    statistics check needs."""

    def __init__(self, path):
        self.fd = os.open(path, os.O_RDWR | os.O_NOCTTY | os.O_NONBLOCK)
        attrs = termios.tcgetattr(self.fd)
        # Raw 8E1 as the text prescribes (a pty ignores speed and parity but not raw mode).
        attrs[0] = 0                                                       # iflag
        attrs[1] = 0                                                       # oflag
        attrs[2] = termios.CS8 | termios.CREAD | termios.CLOCAL | termios.PARENB  # cflag
        attrs[3] = 0                                                       # lflag
        speed = getattr(termios, "B460800", termios.B38400)
        attrs[4] = attrs[5] = speed
        attrs[6][termios.VMIN] = 0
        attrs[6][termios.VTIME] = 0
        termios.tcsetattr(self.fd, termios.TCSANOW, attrs)
        self.decoder = Decoder()
        self.closed = False
        self.packet_number = 0
        self.last_sent_t = None
        self.frames_sent = 0
        self.bad_frames_sent = 0   # corrupted or cut off on purpose
        self.errors_received = 0   # Acks with a non-zero result
        self.acks_received = 0
        self.unknown_received = 0
        self.inits = []            # Init frames, all of them
        self.actual_values = []    # ActualValues frames, all of them
        self.unsolicited = []      # (connection index, frame)
        self.connection = 0        # incremented by each accepted handshake
        self.unexpected_inits = 0  # Init while the client believed it was linked
        self.linked = False
        self.linked_t = 0.0
        self.stray = []            # other frames nobody waited for
        self.latencies = []

    def send(self, command, data=b"", packet_number=None):
        if packet_number is None:
            packet_number = self.packet_number
            self.packet_number = (self.packet_number + 1) % 256
        frame = encode(packet_number, command, data)
        try:
            os.write(self.fd, frame)
        except OSError:
            self.closed = True   # the emulator has gone; the checks that follow fail
        self.last_sent_t = time.monotonic()
        self.frames_sent += 1
        return packet_number, self.last_sent_t

    def send_bad(self, raw):
        """Send bytes that are not a valid frame; they must not count as a valid packet."""
        try:
            os.write(self.fd, raw)
        except OSError:
            self.closed = True
        self.bad_frames_sent += 1

    def poll(self, timeout_s):
        """Read what arrives within timeout_s; returns the decoded frames."""
        frames = []
        if self.closed:
            time.sleep(max(timeout_s, 0.0))
            return frames
        ready, _, _ = select.select([self.fd], [], [], max(timeout_s, 0.0))
        if not ready:
            return frames
        try:
            chunk = os.read(self.fd, 4096)
        except OSError:
            chunk = b""
        if not chunk:
            self.closed = True
            return frames
        now = time.monotonic()
        for frame in self.decoder.feed(now, chunk):
            self._account(frame)
            frames.append(frame)
        return frames

    def _account(self, frame):
        if frame.command == INIT:
            self.inits.append(frame)
            # One already on its way when our InitAck left is not an error.
            if self.linked and frame.t > self.linked_t + 0.05:
                self.unexpected_inits += 1
        elif frame.command == ACTUAL_VALUES:
            self.actual_values.append(frame)
        elif frame.command == UNKNOWN_COMMAND:
            self.unknown_received += 1
        elif frame.command % 2 == 1 and 11 <= frame.command <= 87:
            self.acks_received += 1
            if frame.data and frame.data[0] != 0:
                self.errors_received += 1
        if frame.command in UNSOLICITED:
            self.unsolicited.append((self.connection if self.linked else -1, frame))

    def wait_for(self, predicate, timeout_s):
        deadline = time.monotonic() + timeout_s
        while True:
            remaining = deadline - time.monotonic()
            if remaining <= 0 or self.closed:
                return None
            for frame in self.poll(remaining):
                if predicate(frame):
                    return frame
                if frame.command not in (INIT, ACTUAL_VALUES):
                    self.stray.append(frame)

    def idle(self, duration_s, watchdog_every_s=None):
        """Keep reading for duration_s, sending a Watchdog whenever watchdog_every_s has
        passed since the last packet."""
        end = time.monotonic() + duration_s
        while True:
            now = time.monotonic()
            if now >= end or self.closed:
                return
            step = end - now
            if watchdog_every_s is not None:
                due = self.last_sent_t + watchdog_every_s
                if now >= due:
                    self.send(WATCHDOG)
                    continue
                step = min(step, due - now)
            for frame in self.poll(step):
                if frame.command not in (INIT, ACTUAL_VALUES):
                    self.stray.append(frame)

    def request(self, command, data=b"", ack=None, packet_number=None):
        """Send a command; return its Ack (command + 1, echoed packet number) or None."""
        ack = command + 1 if ack is None else ack
        number, sent_t = self.send(command, data, packet_number)
        reply = self.wait_for(lambda f: f.command in (ack, UNKNOWN_COMMAND) and
                              (f.command == UNKNOWN_COMMAND or f.packet_number == number),
                              REPLY_TIMEOUT_S)
        if reply is not None:
            self.latencies.append(reply.t - sent_t)
        return reply

    def close(self):
        try:
            os.close(self.fd)
        except OSError:
            pass


# ---- the checks ----------------------------------------------------------------------

def check_codec(c):
    """The client's own framing against the byte vectors of the protocol text §1.14."""
    c.equal(crc8(b"123456789"), 0xF4, "codec: CRC-8/0x07 check value of '123456789'")
    vectors = [
        ("Watchdog, packet 0", encode(0, WATCHDOG), "F0 81 49 81 57 00 04 0F"),
        ("InitAck echo 0 result 0", encode(0, INIT_ACK, b"\x00"), "F0 81 7F 81 56 00 02 00 0F"),
        ("GetStimulationMode, packet 1", encode(1, GET_STIM_MODE), "F0 81 76 81 57 01 0A 0F"),
        ("InitChannelListMode, packet 2", encode(2, INIT_CLM, bytes((0, 3, 0, 13, 0, 48, 0))),
         "F0 81 1E 81 5C 02 1E 00 03 00 0D 00 30 00 0F"),
        ("StartChannelListMode, packet 3",
         encode(3, START_CLM, bytes((0, 0, 250, 20, 0, 1, 44, 25))),
         "F0 81 09 81 5F 03 20 00 00 FA 14 00 01 2C 19 0F"),
        ("StopChannelListMode, packet 4", encode(4, STOP_CLM), "F0 81 EF 81 57 04 22 0F"),
        ("SinglePulse, packet 5 (0x0F stuffed)", encode(5, SINGLE_PULSE, bytes((0, 0, 200, 15))),
         "F0 81 9E 81 52 05 24 00 00 C8 81 5A 0F"),
        ("StartChannelListMode 10 mA (0x0A not stuffed)",
         encode(6, START_CLM, bytes((0, 0, 250, 10))), "F0 81 67 81 53 06 20 00 00 FA 0A 0F"),
    ]
    for name, actual, expected in vectors:
        c.equal(actual.hex(" ").upper(), expected, "codec: " + name)
    decoder = Decoder()
    frames = decoder.feed(0.0, encode(0x0F, 0x81, bytes((0xF0, 0x0F, 0x81, 0x55, 0x0A))))
    c.check(len(frames) == 1 and frames[0].packet_number == 0x0F and frames[0].command == 0x81
            and frames[0].data == bytes((0xF0, 0x0F, 0x81, 0x55, 0x0A)) and not decoder.errors,
            "codec: stuffed header and data decode back (round trip)")
    # Checksum 0xA5 / 0x5A goes out as 81 F0 / 81 0F: a start/stop value inside the header.
    for raw in ("F0 81 F0 81 57 C6 0A 0F", "F0 81 0F 81 57 DE 0A 0F"):
        decoder = Decoder()
        frames = decoder.feed(0.0, bytes.fromhex(raw))
        c.check(len(frames) == 1 and frames[0].command == GET_STIM_MODE and not decoder.errors,
                "codec: header checksum byte equal to a delimiter decodes (%s)" % raw,
                "errors %s" % decoder.errors)


def init_clm(lf=0, channels=0x03, lf_channels=0, t2_code=13, t1_code=48, execution=0):
    """InitChannelListMode data (§1.9): t2 = code*0.5+1.5 ms, t1 = code*0.5+1 ms."""
    return bytes((lf, channels, lf_channels, t2_code, t1_code >> 8, t1_code & 0xFF, execution))


def channel(mode, pulse_width_us, current_mA):
    return bytes((mode, pulse_width_us >> 8, pulse_width_us & 0xFF, current_mA))


def expect_result(c, link, name, command, data, expected, ack=None):
    reply = link.request(command, data, ack)
    if reply is None:
        return c.check(False, name, "no answer within %.1f s" % REPLY_TIMEOUT_S)
    if reply.command == UNKNOWN_COMMAND:
        return c.check(False, name, "answered UnknownCommand %s" % reply.data.hex(" "))
    return c.equal(reply.result(), expected, name)


def expect_mode(c, link, command, expected, name):
    reply = link.request(command)
    if reply is None:
        return c.check(False, name, "no answer")
    return c.check(reply.command == command + 1 and len(reply.data) == 2 and
                   reply.data[0] == 0 and reply.data[1] == expected, name,
                   "answer id %d data %s" % (reply.command, reply.data.hex(" ")))


def acknowledge(link, init):
    """InitAck: the header echoes the Init's packet number, the one data byte is the result
    (0 = version accepted), as in the text's InitAck vector."""
    link.send(INIT_ACK, bytes((OK,)), packet_number=init.packet_number)
    link.connection += 1
    link.linked = True
    link.linked_t = link.last_sent_t


def handshake(c, link, label):
    """Wait for an Init and acknowledge it."""
    init = link.wait_for(lambda f: f.command == INIT, 2 * INIT_REPETITION_S + 0.5)
    if not c.check(init is not None, label + ": Init arrives"):
        return False
    c.check(len(init.data) == 1, label + ": Init carries one byte (protocol version)",
            "data %s" % init.data.hex(" "))
    acknowledge(link, init)
    return True


def check_init_repetition(c, link):
    link.idle(3 * INIT_REPETITION_S + 0.2)   # do not answer: Init must keep coming
    times = [f.t for f in link.inits]
    gaps = [b - a for a, b in zip(times, times[1:])]
    c.check(len(times) >= 3, "Init repeats until acknowledged", "%d Inits in %.1f s" %
            (len(times), 3 * INIT_REPETITION_S + 0.2))
    c.check(gaps and all(0.40 <= g <= 0.80 for g in gaps) and
            0.45 <= sum(gaps) / len(gaps) <= 0.60,
            "Init repetition about every 500 ms",
            "gaps " + ", ".join("%.0f ms" % (1000 * g) for g in gaps))
    c.equal(link.stray, [], "nothing but Init before the handshake")


def check_actual_values(c, link, start_t, end_t):
    frames = [f for f in link.actual_values if start_t <= f.t <= end_t]
    span = end_t - start_t
    rate = len(frames) / span if span > 0 else 0.0
    c.check(42.0 <= rate <= 55.0, "ActualValues at ~50 Hz", "%.1f Hz over %.2f s" % (rate, span))
    shapes = all(len(f.data) == 6 for f in frames)
    c.check(frames and shapes, "ActualValues carry angle u16, speed s16, torque s16 (6 bytes)")
    if not frames or not shapes:
        return
    angles = [(f.data[0] << 8) | f.data[1] for f in frames]
    speeds = [signed8(f.data[2]) * 256 + f.data[3] for f in frames]
    torques = [signed8(f.data[4]) * 256 + f.data[5] for f in frames]
    c.check(all(0 <= a < 360 for a in angles), "ActualValues angle within 0..359 degrees",
            "range %d..%d" % (min(angles), max(angles)))
    c.check(all(abs(s) <= 120 for s in speeds), "ActualValues speed plausible (|rpm| <= 120)",
            "range %d..%d rpm" % (min(speeds), max(speeds)))
    c.check(all(abs(t) <= 1000 for t in torques), "ActualValues torque plausible (<= 100 N m)",
            "range %d..%d dNm" % (min(torques), max(torques)))
    # Crank kinematics: the angle advances by speed * 6 deg/s * dt (wrapping at 360).
    worst = 0.0
    for a, b in zip(frames, frames[1:]):
        dt = b.t - a.t
        if dt <= 0 or dt > 0.1:
            continue
        a0, a1 = (a.data[0] << 8) | a.data[1], (b.data[0] << 8) | b.data[1]
        s = 0.5 * ((signed8(a.data[2]) * 256 + a.data[3]) + (signed8(b.data[2]) * 256 + b.data[3]))
        moved = ((a1 - a0 + 180) % 360) - 180
        worst = max(worst, abs(moved - s * 6.0 * ACTUAL_VALUES_INTERVAL_S))
    c.check(worst <= 8.0, "ActualValues angle steps agree with the speed field",
            "worst disagreement %.1f deg per step" % worst)


def check_device_counter(c, link):
    """The device's own packet counter advances by one per unsolicited packet."""
    bad = []
    for (conn_a, a), (conn_b, b) in zip(link.unsolicited, link.unsolicited[1:]):
        if conn_a == conn_b and conn_a >= 0 and b.packet_number != (a.packet_number + 1) % 256:
            bad.append("%d->%d" % (a.packet_number, b.packet_number))
    c.check(not bad, "device counter +1 per unsolicited packet while linked",
            ("jumps " + ", ".join(bad[:5])) if bad else "%d packets" % len(link.unsolicited))


def run(fesctl):
    c = Checks()
    check_codec(c)
    tmp = tempfile.mkdtemp(prefix="sm2client-")
    path = os.path.join(tmp, "rs2")
    emulator = subprocess.Popen([fesctl, "emulate", "rehastim2", "--link", path, "--motomed",
                                 "--duration-s", str(EMULATOR_DURATION_S), "--json"],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    started = time.monotonic()
    while not os.path.exists(path) and time.monotonic() - started < 5.0:
        if emulator.poll() is not None:
            break
        time.sleep(0.01)
    if not c.check(os.path.exists(path), "emulator publishes the link", path):
        emulator.kill()
        out, err = emulator.communicate()
        print(err.decode(errors="replace"))
        return c
    # The emulator's own clock (and its --duration-s) starts when the link exists; under a
    # sanitizer on a loaded machine that can be most of a second after the launch.
    started = time.monotonic()
    link = Link(path)
    single_pulses = 0
    errors_expected = 0
    try:
        # 1. Init every 500 ms until acknowledged.
        check_init_repetition(c, link)
        # 2. Handshake; no further Init.
        handshake(c, link, "handshake")
        linked_t = time.monotonic()

        # 3. Mode queries in start mode.
        expect_mode(c, link, GET_STIM_MODE, 0, "GetStimulationMode: start mode (0)")
        expect_mode(c, link, GET_MOTOMED_MODE, 0, "GetMotomedMode: start mode (0)")

        # 4. Wrong mode and parameter errors before any channel list exists.
        expect_result(c, link, "StartChannelListMode before init -> wrong mode (-3)",
                      START_CLM, channel(0, 250, 20) + channel(0, 300, 25), WRONG_MODE)
        invalid_inits = [
            ("t1 6 ms below the 8 ms minimum", init_clm(t1_code=10)),
            ("t1 code 2049 above 1025 ms", init_clm(t1_code=2049)),
            ("t2 7.5 ms below the 8 ms minimum", init_clm(t2_code=12)),
            ("low-frequency factor 8 above 7", init_clm(lf=8)),
            ("six data bytes instead of seven", init_clm()[:6]),
        ]
        for what, data in invalid_inits:
            expect_result(c, link, "InitChannelListMode " + what + " -> parameter error (-2)",
                          INIT_CLM, data, PARAMETER_ERROR)
        errors_expected += 1 + len(invalid_inits)
        expect_mode(c, link, GET_STIM_MODE, 0, "GetStimulationMode: still start mode after "
                    "rejected inits")

        # 4b. Too many parameters on the mode queries; transfer errors; a cut-off frame.
        for query in (GET_STIM_MODE, GET_MOTOMED_MODE):
            reply = link.request(query, b"\x00")
            c.check(reply is not None and reply.command == query + 1 and
                    reply.data == bytes((u8(PARAMETER_ERROR),)),
                    "%s with an extra data byte -> its Ack, parameter error (-2), no mode" %
                    ("GetStimulationMode" if query == GET_STIM_MODE else "GetMotomedMode"),
                    "reply %s" % (reply.raw.hex(" ") if reply else "none"))
        errors_expected += 2
        number = link.packet_number
        link.packet_number += 1
        corrupted = bytearray(encode(number, INIT_CLM, init_clm()))
        corrupted[2] ^= 0x01                                   # checksum
        link.send_bad(bytes(corrupted))
        reply = link.wait_for(lambda f: f.command == INIT_CLM_ACK, REPLY_TIMEOUT_S)
        c.check(reply is not None and reply.packet_number == number and
                reply.data == bytes((u8(TRANSFER_ERROR),)),
                "InitChannelListMode with a wrong checksum -> transfer error (-1)",
                "reply %s" % (reply.raw.hex(" ") if reply else "none"))
        number = link.packet_number
        link.packet_number += 1
        corrupted = bytearray(encode(number, GET_STIM_MODE))
        corrupted[4] = (len(corrupted) - 6 + 1) ^ STUFF_KEY    # length one too many
        link.send_bad(bytes(corrupted))
        reply = link.wait_for(lambda f: f.command == GET_STIM_MODE_ACK, REPLY_TIMEOUT_S)
        c.check(reply is not None and reply.packet_number == number and
                reply.data == bytes((u8(TRANSFER_ERROR),)),
                "GetStimulationMode with a wrong length byte -> transfer error (-1)",
                "reply %s" % (reply.raw.hex(" ") if reply else "none"))
        errors_expected += 2
        cut_off = encode(link.packet_number, GET_STIM_MODE)[:6]
        assert cut_off[-1] != STUFF
        link.send_bad(cut_off)
        expect_mode(c, link, GET_STIM_MODE, 0, "a frame cut off by a new start byte is dropped;"
                    " the next one is answered (start mode)")

        # 5. Single pulse from start mode (0x0F current is stuffed), bad channel index.
        expect_result(c, link, "SinglePulse channel index 0, 200 us, 15 mA -> 0",
                      SINGLE_PULSE, channel(0, 200, 15), OK)
        single_pulses += 1
        expect_result(c, link, "SinglePulse channel index 8 -> parameter error (-2)",
                      SINGLE_PULSE, channel(8, 200, 15), PARAMETER_ERROR)
        errors_expected += 1

        # 6. Valid channel list: channels 1+2, t2 8 ms, t1 25 ms.
        expect_result(c, link, "InitChannelListMode ch1+2, t1 25 ms, t2 8 ms -> 0",
                      INIT_CLM, init_clm(), OK)
        expect_mode(c, link, GET_STIM_MODE, 1, "GetStimulationMode: initialised (1)")
        invalid_starts = [
            ("current 131 mA above 130", channel(0, 250, 131) + channel(0, 300, 25)),
            ("pulse width 501 us above 500", channel(0, 501, 20) + channel(0, 300, 25)),
            ("mode 3 (neither single, doublet nor triplet)", channel(3, 250, 20) +
             channel(0, 300, 25)),
            ("one channel for two declared", channel(0, 250, 20)),
        ]
        for what, data in invalid_starts:
            expect_result(c, link, "StartChannelListMode " + what + " -> parameter error (-2)",
                          START_CLM, data, PARAMETER_ERROR)
        errors_expected += len(invalid_starts)
        expect_mode(c, link, GET_STIM_MODE, 1, "GetStimulationMode: still initialised after "
                    "rejected starts")
        expect_result(c, link, "StartChannelListMode ch1 250 us 20 mA, ch2 300 us 25 mA -> 0",
                      START_CLM, channel(0, 250, 20) + channel(0, 300, 25), OK)
        expect_mode(c, link, GET_STIM_MODE, 2, "GetStimulationMode: started (2)")
        expect_result(c, link, "StartChannelListMode update, 10 mA (0x0A) and 15 mA (0x0F) -> 0",
                      START_CLM, channel(1, 200, 10) + channel(2, 240, 15), OK)

        # 7. Packet numbers that are special bytes must be stuffed by both ends, and a
        #    checksum whose XOR with 0x55 is a start or stop byte must not break the frame.
        delimiter_crc = [n for n in range(256)
                         if crc8(stuff(bytes((n, GET_STIM_MODE)))) in (0xA5, 0x5A)]
        for special in sorted([0x0F, 0x81, 0xF0] + delimiter_crc):
            while link.packet_number != special:
                link.send(WATCHDOG)
                link.idle(0.002)
            reply = link.request(GET_STIM_MODE)
            c.check(reply is not None and reply.command == GET_STIM_MODE_ACK and
                    reply.packet_number == special and reply.data == bytes((0, 2)),
                    "GetStimulationMode packet number 0x%02X %s answered with it echoed" %
                    (special, "(stuffed)" if special in SPECIAL else
                     "(checksum on the wire is 81 %02X)" % (crc8(stuff(bytes((special,
                                                            GET_STIM_MODE)))) ^ STUFF_KEY)),
                    "reply %s" % (reply.raw.hex(" ") if reply else "none"))

        # 8. Watchdogs alone keep the link while stimulating (3 x 0.6 s > 1.2 s).
        link.idle(1.8, watchdog_every_s=0.6)
        c.equal(link.unexpected_inits, 0, "Watchdog every 600 ms for 1.8 s keeps the link")
        expect_mode(c, link, GET_STIM_MODE, 2, "GetStimulationMode: still started after "
                    "watchdogs")

        # 9. Stop, MOTOmed mode, unknown command.
        expect_result(c, link, "StopChannelListMode -> 0", STOP_CLM, b"", OK)
        expect_mode(c, link, GET_STIM_MODE, 0, "GetStimulationMode: start mode after stop")
        expect_mode(c, link, GET_MOTOMED_MODE, 0, "GetMotomedMode: start mode (0)")
        reply = link.request(99, b"", ack=UNKNOWN_COMMAND)
        c.check(reply is not None and reply.command == UNKNOWN_COMMAND and reply.data == b"\x63",
                "unknown command id 99 -> UnknownCommand echoing 99",
                "reply %s" % (reply.raw.hex(" ") if reply else "none"))
        check_actual_values(c, link, linked_t, time.monotonic())
        c.equal(link.unexpected_inits, 0, "no Init while linked")

        # 10. Silence beyond the watchdog timeout while stimulating: device restarts with Init.
        expect_result(c, link, "InitChannelListMode again -> 0", INIT_CLM, init_clm(), OK)
        expect_result(c, link, "StartChannelListMode again -> 0", START_CLM,
                      channel(0, 250, 20) + channel(0, 300, 25), OK)
        link.linked = False
        silent_from = link.last_sent_t
        init = link.wait_for(lambda f: f.command == INIT, WATCHDOG_TIMEOUT_S + 1.0)
        silence = (init.t - silent_from) if init else float("nan")
        c.check(init is not None and WATCHDOG_TIMEOUT_S - 0.05 <= silence <= WATCHDOG_TIMEOUT_S
                + 0.6, "silence > 1200 ms: device sends Init again",
                "first Init %.0f ms after our last packet" % (1000 * silence))
        if init is not None:
            acknowledge(link, init)
            expect_mode(c, link, GET_STIM_MODE, 0,
                        "after the watchdog expiry stimulation is back in start mode")
            expect_mode(c, link, GET_MOTOMED_MODE, 0, "after the watchdog expiry MOTOmed is in "
                        "start mode")
        print("info: scripted sequence done after %.1f s" % (time.monotonic() - started))
        # 11. Keep the link until shortly before the emulator's end, then stop talking.
        last_t = started + EMULATOR_DURATION_S - 0.4
        link.idle(max(0.0, last_t - time.monotonic()), watchdog_every_s=0.3)
        c.check(not link.closed, "link still open when the scripted sequence ends",
                "%.1f s of the %.1f s run used" % (time.monotonic() - started,
                                                   EMULATOR_DURATION_S))
        c.equal(link.unexpected_inits, 0, "no Init while linked (after the re-handshake)")
        sent_total = link.frames_sent
        link.linked = False
        link.idle(2.0)
        check_device_counter(c, link)
        c.equal(link.decoder.errors, [], "every frame from the device is well formed")
        c.equal([(f.command, f.data.hex()) for f in link.stray], [],
                "no unrequested frames from the device")
        if link.latencies:
            print("info: %d replies, response time mean %.1f ms, max %.1f ms" %
                  (len(link.latencies), 1000 * sum(link.latencies) / len(link.latencies),
                   1000 * max(link.latencies)))
    finally:
        link.close()
    try:
        out, err = emulator.communicate(timeout=5.0)
    except subprocess.TimeoutExpired:
        emulator.kill()
        out, err = emulator.communicate()
    c.equal(emulator.returncode, 0, "emulator exits 0")
    try:
        stats = json.loads(out.decode())
    except ValueError:
        c.check(False, "emulator prints JSON statistics", out.decode(errors="replace")[:400])
        return c
    print("info: emulator statistics " + json.dumps(stats, sort_keys=True))
    c.equal(stats.get("handshakes"), 2, "statistics: handshakes = 2 (start, after expiry)")
    c.equal(stats.get("frames_received"), sent_total, "statistics: frames_received = frames sent")
    c.equal(stats.get("receive_errors"), link.bad_frames_sent,
            "statistics: receive_errors = corrupted and cut-off frames sent (3)")
    c.equal(stats.get("watchdog_expiries"), 1, "statistics: watchdog_expiries = 1 (provoked)")
    c.equal(stats.get("unknown_commands"), link.unknown_received,
            "statistics: unknown_commands = UnknownCommand received")
    c.equal(stats.get("acks_sent"), link.acks_received, "statistics: acks_sent = Acks received")
    c.equal(stats.get("inits_sent"), len(link.inits), "statistics: inits_sent = Inits received")
    # At the end of the run the emulator snapshots its statistics while its device thread
    # still sends ActualValues for a moment, and the closing pty may drop the last frame
    # written: allow one frame either way at shutdown, nothing else.
    lost = (stats.get("actual_values_sent") or 0) - len(link.actual_values)
    c.check(lost in (-1, 0, 1), "statistics: actual_values_sent = ActualValues received (+-1 "
            "at shutdown)", "sent %r, received %d" % (stats.get("actual_values_sent"),
                                                  len(link.actual_values)))
    c.equal(stats.get("single_pulses"), single_pulses, "statistics: single_pulses")
    c.equal(link.errors_received, errors_expected, "error results received = provoked")
    c.equal(stats.get("errors_answered"), link.errors_received,
            "statistics: errors_answered = error results received")
    return c


def main():
    if len(sys.argv) != 2:
        print("usage: %s <path to fesctl>" % sys.argv[0])
        return 2
    begin = time.monotonic()
    checks = run(sys.argv[1])
    print("info: %.1f s" % (time.monotonic() - begin))
    print("%d passed, %d failed" % (checks.passed, checks.failed))
    return 0 if checks.failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
