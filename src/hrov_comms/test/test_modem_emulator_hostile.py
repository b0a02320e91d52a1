"""The modem_emulator process under hostile input (issue 14), on its own TCP ports.

  * a second client on a port that has one is refused with an ERROR line, the first keeps working;
  * AT*SEND with a length beyond the maximum burst (999999999) answers ERROR at once, the rest of
    that line (40 MB here) is dropped and the next command is answered;
  * a 10 MB line without a line end answers ERROR, and the connection goes on;
  * the process's peak resident memory (VmHWM) grows by less than 8 MB over the probe, which
    pushes 10 MB + 40 MB of junk through one connection.

Run: /usr/bin/python3 -m pytest src/hrov_comms/test/test_modem_emulator_hostile.py (workspace
sourced, so that `modem_emulator` is found in devel/lib/hrov_comms).
"""
import os
import re
import select
import shutil
import signal
import socket
import subprocess
import time

import pytest

WAIT_S = 20.0  # wall seconds for any one answer (slow shared machine)


def emulator_exe():
    for d in os.environ.get("CMAKE_PREFIX_PATH", "").split(":"):
        p = os.path.join(d, "lib", "hrov_comms", "modem_emulator")
        if os.access(p, os.X_OK):
            return p
    pytest.skip("modem_emulator not built (source devel/setup.bash)")


def vm_kb(pid, key):
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith(key + ":"):
                return int(line.split()[1])
    raise AssertionError("no %s in /proc/%d/status" % (key, pid))


class Conn:
    def __init__(self, port):
        self.s = socket.create_connection(("127.0.0.1", port), timeout=WAIT_S)
        self.buf = b""

    def send(self, data):
        self.s.sendall(data)

    def line(self, timeout=WAIT_S):
        """The next answer line (without its \\r\\n); None when the peer closed."""
        end = time.time() + timeout
        while b"\n" not in self.buf:
            left = end - time.time()
            assert left > 0, "no answer line within %.0f s (have %r)" % (timeout, self.buf[:80])
            r, _, _ = select.select([self.s], [], [], left)
            if r:
                chunk = self.s.recv(65536)
                if not chunk:
                    return None
                self.buf += chunk
        line, self.buf = self.buf.split(b"\n", 1)
        return line.rstrip(b"\r").decode("latin-1")

    def answer(self, timeout=WAIT_S):
        """The next answer to a command: notifications (DELIVERED..., FAILED...) skipped."""
        while True:
            line = self.line(timeout)
            if line is None or not line.startswith(("DELIVERED", "FAILED")):
                return line

    def close(self):
        self.s.close()


@pytest.fixture
def emulator():
    exe = emulator_exe()
    p = subprocess.Popen([exe, "--seed", "3"], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True,
                         start_new_session=True)
    try:
        first = p.stdout.readline()
        m = re.match(r"modem_emulator: topside 127\.0\.0\.1:(\d+) vehicle 127\.0\.0\.1:(\d+)", first)
        assert m, "unexpected first line %r" % first
        yield p, int(m.group(1)), int(m.group(2))
    finally:
        os.killpg(p.pid, signal.SIGTERM)
        try:
            p.wait(10)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait(10)


def test_second_client_is_refused_and_the_first_keeps_working(emulator):
    _, top, _ = emulator
    a = Conn(top)
    a.send(b"ATI0\r\n")
    assert a.line().startswith("hrov_comms")
    b = Conn(top)
    refused = b.line()
    assert refused is not None and refused.startswith("ERROR "), refused
    assert "client" in refused, refused
    assert b.line() is None  # and closed
    b.close()
    a.send(b"AT*SEND,5,2,hello\r\n")
    assert a.line() == "OK"
    a.close()
    # Once the first client has gone, a new one is served.
    c = Conn(top)
    for _ in range(100):  # the emulator notices the close on its next service tick (2 ms)
        c.send(b"ATI0\r\n")
        got = c.line()
        if got is None or not got.startswith("ERROR"):
            break
        c.close()
        c = Conn(top)
    assert got is not None and got.startswith("hrov_comms"), got
    c.close()


def test_oversized_length_and_endless_line_answer_error_with_bounded_memory(emulator):
    p, top, _ = emulator
    a = Conn(top)
    a.send(b"ATI0\r\n")
    assert a.line().startswith("hrov_comms")
    hwm0 = vm_kb(p.pid, "VmHWM")

    a.send(b"AT*SEND,999999999,2,")
    err = a.line()
    assert err.startswith("ERROR ") and "999999999" in err and "1024" in err, err
    junk = b"x" * (1 << 20)
    for _ in range(40):  # 40 MB without a line end: the rest of that rejected line, dropped
        a.send(junk)
    a.send(b"\r\nAT*SEND,5,2,hello\r\n")
    assert a.line() == "OK"  # the connection still takes commands

    for _ in range(10):  # a 10 MB line without a newline
        a.send(junk)
    err3 = a.answer()
    assert err3.startswith("ERROR ") and "line" in err3, err3
    a.send(b"\nATI0\r\n")
    assert a.answer().startswith("hrov_comms")
    grown = vm_kb(p.pid, "VmHWM") - hwm0
    print("modem_emulator VmHWM %d kB before, grew by %d kB over 50 MB of hostile input" % (hwm0, grown))
    assert grown < 8 * 1024, "peak memory grew by %d kB" % grown
    a.close()
