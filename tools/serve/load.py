#!/usr/bin/env python3
"""Load run of `quadface serve` (issue 18; docs/serve.md "Load"): N clients for S seconds on
127.0.0.1, half keep-alive and half a new connection per request, each alternating /api/heads and
/api/render?size=128&session=cN with no pause. Prints per-client answers, the median and p95
latency (all requests, and renders alone), the share of 503s, and the server's RSS before and
after (and its peak). usage: load.py QUADFACE_BINARY [--clients 20] [--seconds 60] [--fdt DIR]
Standard library only; the server is started here and stopped at the end."""
import argparse
import http.client
import json
import os
import re
import signal
import statistics
import subprocess
import sys
import threading
import time


def rss_mb(pid, field="VmRSS"):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def percentile(values, p):
    if not values:
        return float("nan")
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(p * (len(ordered) - 1) + 0.5))]


def client(index, port, keep_alive, deadline, out):
    stats = {"client": index, "keep_alive": keep_alive, "status": {}, "errors": 0,
             "ms": [], "render_ms": [], "heads_ms": [], "renders_200": 0, "render_status": {}}
    conn = None
    k = 0
    while time.monotonic() < deadline:
        render = k % 2 == 1
        k += 1
        target = (f"/api/render?expr=smile&t={(k % 21) / 10:.1f}&size=128&session=c{index}"
                  if render else "/api/heads")
        start = time.monotonic()
        try:
            if conn is None:
                conn = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
            conn.request("GET", target, headers={} if keep_alive else {"Connection": "close"})
            res = conn.getresponse()
            res.read()
            ms = (time.monotonic() - start) * 1000.0
            stats["status"][res.status] = stats["status"].get(res.status, 0) + 1
            stats["ms"].append(ms)
            if render:
                stats["render_ms"].append(ms)
                stats["renders_200"] += res.status == 200
                stats["render_status"][res.status] = stats["render_status"].get(res.status, 0) + 1
            else:
                stats["heads_ms"].append(ms)
            if not keep_alive or res.getheader("Connection", "").lower() == "close":
                conn.close()
                conn = None
        except (OSError, http.client.HTTPException):
            stats["errors"] += 1
            if conn is not None:
                conn.close()
            conn = None
    if conn is not None:
        conn.close()
    out[index] = stats


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("--clients", type=int, default=20)
    ap.add_argument("--seconds", type=float, default=60)
    ap.add_argument("--fdt", default=None)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    cmd = [a.binary, "serve", "--port", "0", "--quiet"] + (["--fdt", a.fdt] if a.fdt else [])
    server = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        line = server.stdout.readline()
        m = re.search(r"http://127\.0\.0\.1:(\d+)/", line)
        if not m:
            print("load: the server did not start: " + line + server.stderr.read(), file=sys.stderr)
            return 1
        port = int(m.group(1))
        rss_before = rss_mb(server.pid)
        deadline = time.monotonic() + a.seconds
        results = {}
        threads = [threading.Thread(target=client, args=(i, port, i % 2 == 0, deadline, results))
                   for i in range(a.clients)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        rss_after = rss_mb(server.pid)
        rss_peak = rss_mb(server.pid, "VmHWM")
    finally:
        server.send_signal(signal.SIGINT)
        try:
            server.wait(10)
        except subprocess.TimeoutExpired:
            server.kill()
            server.wait()
    stats = [results[i] for i in range(a.clients)]
    every = [ms for s in stats for ms in s["ms"]]
    renders = [ms for s in stats for ms in s["render_ms"]]
    heads = [ms for s in stats for ms in s["heads_ms"]]
    render_status = {}
    for s in stats:
        for code, n in s["render_status"].items():
            render_status[code] = render_status.get(code, 0) + n
    status = {}
    for s in stats:
        for code, n in s["status"].items():
            status[code] = status.get(code, 0) + n
    total = sum(status.values())
    report = {
        "clients": a.clients, "seconds": a.seconds, "requests": total,
        "status": {str(k): v for k, v in sorted(status.items())},
        "errors": sum(s["errors"] for s in stats),
        "share_503": status.get(503, 0) / total if total else float("nan"),
        "median_ms": statistics.median(every) if every else float("nan"),
        "p95_ms": percentile(every, 0.95),
        "render_median_ms": statistics.median(renders) if renders else float("nan"),
        "render_p95_ms": percentile(renders, 0.95),
        "heads_median_ms": statistics.median(heads) if heads else float("nan"),
        "heads_p95_ms": percentile(heads, 0.95),
        "render_status": {str(k): v for k, v in sorted(render_status.items())},
        "renders_200_per_client": [s["renders_200"] for s in stats],
        "answers_per_client": [sum(s["status"].values()) for s in stats],
        "keep_alive_renders_200": sum(s["renders_200"] for s in stats if s["keep_alive"]),
        "new_connection_renders_200": sum(s["renders_200"] for s in stats if not s["keep_alive"]),
        "rss_mb_before": round(rss_before, 1), "rss_mb_after": round(rss_after, 1),
        "rss_mb_peak": round(rss_peak, 1),
    }
    print(json.dumps(report, indent=1))
    starved = [s["client"] for s in stats if s["renders_200"] == 0]
    if starved:
        print(f"load: clients without a single frame: {starved}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
