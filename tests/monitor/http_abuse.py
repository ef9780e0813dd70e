#!/usr/bin/env python3
"""Bad HTTP against gyro-monitor: every case gets an error status, none crashes it or stalls
the page of a page that is open meanwhile.
  http_abuse.py PORT
Cases: a malformed request line, an over-long URL, an over-long header, unknown paths, '..' in
a path (raw and %2e%2e), methods that would change something, a bad run id, one page too many,
200 connections opened at once and dropped, then 200 held open (half of them after a partial
request), a request never finished (408 after 5 s). Meanwhile a
page (an SSE stream) is read: no gap between its frames may exceed MAX_GAP_S, and a snapshot
asked for during the 200 connections must come within MAX_GAP_S.
"""
import socket
import sys
import threading
import time

PORT = int(sys.argv[1])
MAX_GAP_S = 1.5  # frames come every 0.125 s; under ASan on 2 busy cores, allow a lot
failures = []


def fail(why):
    failures.append(why)
    print("FAIL:", why, flush=True)


def request(raw, timeout=5.0):
    """Sends raw bytes, returns the status code of the answer (0: the connection was closed)."""
    with socket.create_connection(("127.0.0.1", PORT), timeout=timeout) as s:
        s.sendall(raw)
        data = b""
        try:
            while b"\r\n" not in data:
                chunk = s.recv(4096)
                if not chunk:
                    break
                data += chunk
        except ConnectionResetError:
            pass
    line = data.split(b"\r\n", 1)[0].decode("latin-1")
    return int(line.split()[1]) if line.startswith("HTTP/1.") and len(line.split()) > 1 else 0


def expect(name, raw, allowed, timeout=5.0):
    try:
        code = request(raw, timeout)
    except OSError as e:
        return fail(f"{name}: {e}")
    ok = code in allowed
    print(f"{'ok  ' if ok else 'FAIL'} {name}: {code} (expected {sorted(allowed)})", flush=True)
    if not ok:
        failures.append(name)


class Page(threading.Thread):
    """An open page: reads the SSE stream, records the largest gap between two frames."""

    def __init__(self):
        super().__init__(daemon=True)
        self.frames, self.max_gap, self.stop, self.error = 0, 0.0, False, None

    def run(self):
        try:
            with socket.create_connection(("127.0.0.1", PORT), timeout=10) as s:
                s.sendall(b"GET /api/events HTTP/1.1\r\nHost: x\r\nAccept: text/event-stream\r\n\r\n")
                last, buf = None, b""
                while not self.stop:
                    chunk = s.recv(65536)
                    if not chunk:
                        self.error = "the stream ended"
                        return
                    buf += chunk
                    while b"\n\n" in buf:
                        frame, buf = buf.split(b"\n\n", 1)
                        if b"data: {" not in frame:
                            continue
                        now = time.monotonic()
                        if last is not None:
                            self.max_gap = max(self.max_gap, now - last)
                        last = now
                        self.frames += 1
        except OSError as e:
            self.error = str(e)


page = Page()
page.start()
# A client that never finishes its request is answered 408 once the front gives up on it
# (after 5 s: meanwhile, the other cases).
slow = threading.Thread(target=expect, args=("half a request, then silence", b"GET / HTTP/1.1\r\nHost:", {408}, 10.0))
slow.start()
time.sleep(1.0)

H = b"Host: 127.0.0.1\r\n"
expect("malformed request line", b"GARBAGE\r\n\r\n", {400})
expect("binary junk", bytes(range(256)) * 4 + b"\r\n\r\n", {400})
expect("over-long URL (20 kB)", b"GET /" + b"a" * 20000 + b" HTTP/1.1\r\n" + H + b"\r\n", {400, 414})
expect("over-long header (20 kB)", b"GET / HTTP/1.1\r\n" + H + b"X-Long: " + b"b" * 20000 + b"\r\n\r\n", {400, 431})
expect("unknown path", b"GET /nope HTTP/1.1\r\n" + H + b"\r\n", {404})
expect("unknown API", b"GET /api/stop HTTP/1.1\r\n" + H + b"\r\n", {404})
expect("'..' in the path", b"GET /../../etc/passwd HTTP/1.1\r\n" + H + b"\r\n", {400})
expect("'..' encoded", b"GET /%2e%2e/%2e%2e/etc/passwd HTTP/1.1\r\n" + H + b"\r\n", {400})
expect("a file beside the page", b"GET /package.json HTTP/1.1\r\n" + H + b"\r\n", {404})
expect("POST", b"POST /api/state HTTP/1.1\r\n" + H + b"Content-Length: 2\r\n\r\n{}", {405})
expect("DELETE", b"DELETE / HTTP/1.1\r\n" + H + b"\r\n", {405})
expect("PUT with a large body", b"PUT / HTTP/1.1\r\n" + H + b"Content-Length: 100000000\r\n\r\n", {405, 413})
expect("bad run id", b"GET /api/events?run=zzz HTTP/1.1\r\n" + H + b"\r\n", {400})
expect("the page", b"GET / HTTP/1.1\r\n" + H + b"\r\n", {200})

# One page too many: kMaxStreams (16) streams are open, the next is refused.
streams = []
for i in range(15):  # the open page is the 16th
    s = socket.create_connection(("127.0.0.1", PORT), timeout=5)
    s.sendall(b"GET /api/events HTTP/1.1\r\n" + H + b"\r\n")
    streams.append(s)
time.sleep(0.5)
expect("a 17th page (16 allowed)", b"GET /api/events HTTP/1.1\r\n" + H + b"\r\n", {503})
for s in streams:
    s.close()
time.sleep(0.5)


def storm(hold):
    """200 connections at once, half of them after half a request; with hold, a snapshot is
    asked for while they are all still open (none may hold a worker), then they are dropped."""
    t0 = time.monotonic()
    conns = []
    for i in range(200):
        try:
            c = socket.create_connection(("127.0.0.1", PORT), timeout=5)
            if i % 2:
                c.sendall(b"GET /api/st")
            conns.append(c)
        except OSError as e:
            fail(f"connection {i} of 200: {e}")
            break
    opened = time.monotonic() - t0
    if not hold:
        for c in conns:
            c.close()
    snap_t0 = time.monotonic()
    code = request(b"GET /api/state HTTP/1.1\r\n" + H + b"\r\n", timeout=10)
    snap = time.monotonic() - snap_t0
    for c in conns:
        c.close()
    what = "held open" if hold else "dropped"
    print(f"200 connections opened in {opened:.2f} s, {what}; a snapshot meanwhile: {code} in {snap:.2f} s", flush=True)
    if code != 200 or snap > MAX_GAP_S:
        fail(f"a snapshot with 200 connections {what}: {code} after {snap:.2f} s")


storm(hold=False)
storm(hold=True)
slow.join()

time.sleep(1.5)
expect("the page after it all", b"GET / HTTP/1.1\r\n" + H + b"\r\n", {200})
page.stop = True
time.sleep(0.3)
print(f"the open page got {page.frames} frames, largest gap {page.max_gap:.2f} s", flush=True)
if page.error:
    fail(f"the open page: {page.error}")
if page.max_gap > MAX_GAP_S:
    fail(f"the open page stalled: {page.max_gap:.2f} s between two frames")
if page.frames < 20:
    fail(f"the open page got only {page.frames} frames")
sys.exit(1 if failures else 0)
