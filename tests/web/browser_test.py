#!/usr/bin/env python3
"""The caregiver app in a real browser: Debian's chromium, headless, driven over the
DevTools protocol, against the real seekd binary on loopback ports.

An operator opens the app with a token, finds the glasses on the arena with the two simulated
robots together (recognition in rendered frames, so there is a photo), reloads mid-search and
sees the search go on with no event twice, sees the result with the photo and the place, both
robots and their routes on the map; a viewer token cannot start a search. Prints the time from an event being stored to it being on the page (p50/p99)
and the page's transfer size on first load. --screenshots DIR saves phone and desktop pictures.

Exit 0: passed; 77: skipped (no chromium or no python3-websocket; the reason is printed)."""

import argparse
import base64
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.request

try:
    import websocket  # python3-websocket
except ImportError:
    websocket = None

FAILURES = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        FAILURES.append(what)
    return ok


def wait_for(predicate, timeout, what):
    deadline = time.time() + timeout
    while time.time() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(0.1)
    raise TimeoutError(what)


class Seekd:
    """seekd with tokens, an opencv-detecting simulated robot and the arena imported."""

    def __init__(self, args, work):
        db = os.path.join(work, "seekd.db")
        self.tokens = {}
        for role in ("viewer", "operator", "admin"):
            made = subprocess.run([args.seekd, "token", "create", "--db", db, "--name",
                                   role + "-1", "--role", role],
                                  capture_output=True, text=True, check=True)
            self.tokens[role] = made.stdout.strip()
        config = os.path.join(work, "seekd.yaml")
        with open(config, "w") as f:
            f.write("robots:\n"
                    "  - {id: sim-1, adapter: sim, start: [8.5, 6.5, 3.14159], time_scale: 6,\n"
                    "     noise: false, seed: 1, detector: opencv,\n"
                    "     objects: [{object: glasses, xy: [0.55, 3.65]}]}\n"
                    "  - {id: sim-2, adapter: sim, start: [4.5, 3.0, 0], time_scale: 6,\n"
                    "     noise: false, seed: 2, detector: opencv,\n"
                    "     objects: [{object: glasses, xy: [0.55, 3.65]}]}\n")
        self.log_path = os.path.join(work, "seekd.log")
        self.log = open(self.log_path, "w")
        self.proc = subprocess.Popen([args.seekd, "--config", config, "--db", db,
                                      "--listen", "127.0.0.1:0", "--http-listen", "127.0.0.1:0"],
                                     stdout=self.log, stderr=subprocess.STDOUT)
        self.http = wait_for(self._http_port, 20, "seekd did not report its HTTP port")
        self.base = f"http://127.0.0.1:{self.http}"

    def _http_port(self):
        with open(self.log_path) as f:
            m = re.search(r"JSON API on http://127\.0\.0\.1:(\d+)", f.read())
        return int(m.group(1)) if m else None

    def call(self, method, body, role="admin"):
        request = urllib.request.Request(
            f"{self.base}/seekd.v1.{method}", data=json.dumps(body).encode(),
            headers={"Content-Type": "application/json",
                     "Authorization": "Bearer " + self.tokens[role]})
        return json.load(urllib.request.urlopen(request, timeout=30))

    def import_arena(self, data):
        with open(os.path.join(data, "arena.yaml")) as f:
            yaml = f.read()
        with open(os.path.join(data, "arena.pgm"), "rb") as f:
            image = base64.b64encode(f.read()).decode()
        self.call("MapService/ImportMap", {"name": "arena", "yaml": yaml, "imageData": image})
        with open(os.path.join(data, "arena.geojson")) as f:
            self.call("LocationService/ImportLocations", {"map": "arena", "geojson": f.read()})
        with open(os.path.join(data, "images", "objects", "glasses.jpg"), "rb") as f:
            self.call("ObjectService/AddObjectImage",
                      {"object": "glasses", "data": base64.b64encode(f.read()).decode()})

    def stop(self):
        self.proc.terminate()
        try:
            self.proc.wait(10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
        self.log.close()


class Browser:
    """Headless chromium and one page, over the DevTools protocol."""

    def __init__(self, chromium, work):
        profile = os.path.join(work, "profile")
        self.proc = subprocess.Popen(
            [chromium, "--headless=new", "--no-sandbox", "--disable-gpu", "--no-first-run",
             "--no-default-browser-check", "--hide-scrollbars", "--remote-debugging-port=0",
             "--remote-debugging-address=127.0.0.1", f"--user-data-dir={profile}",
             "about:blank"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        port_file = os.path.join(profile, "DevToolsActivePort")
        wait_for(lambda: os.path.exists(port_file) and open(port_file).read().strip(), 30,
                 "chromium did not open its DevTools port")
        port = int(open(port_file).read().split()[0])
        pages = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json", timeout=5))
        page = next(p for p in pages if p["type"] == "page")
        self.ws = websocket.create_connection(page["webSocketDebuggerUrl"], timeout=30)
        self.next_id = 0
        self.send("Page.enable")
        self.send("Runtime.enable")

    def send(self, method, **params):
        self.next_id += 1
        self.ws.send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            reply = json.loads(self.ws.recv())
            if reply.get("id") == self.next_id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply.get("result", {})

    def js(self, expression):
        result = self.send("Runtime.evaluate", expression=expression, awaitPromise=True,
                           returnByValue=True)
        if "exceptionDetails" in result:
            raise RuntimeError(f"{expression}: {result['exceptionDetails']}")
        return result["result"].get("value")

    def size(self, width, height, mobile):
        self.send("Emulation.setDeviceMetricsOverride", width=width, height=height,
                  deviceScaleFactor=1, mobile=mobile)

    def go(self, url):
        self.send("Page.navigate", url=url)
        wait_for(lambda: self.js("document.readyState") == "complete", 20, "page load " + url)

    def wait(self, expression, timeout, what):
        return wait_for(lambda: self.js(expression), timeout, what)

    def screenshot(self, path):
        shot = self.send("Page.captureScreenshot", format="png", captureBeyondViewport=False)
        with open(path, "wb") as f:
            f.write(base64.b64decode(shot["data"]))

    def stop(self):
        try:
            self.ws.close()
        finally:
            self.proc.terminate()
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()


FEED = "[...document.querySelectorAll('#feed li')].map(li => Number(li.dataset.sequence))"


def find_glasses(browser, base):
    browser.go(base + "/#/find")
    browser.wait("document.querySelector('input[value=glasses]') !== null", 20, "the Find view")
    browser.js("document.querySelector('input[value=glasses]').click()")
    browser.js("document.getElementById('start').click()")


def run(args, work):
    seekd = Seekd(args, work)
    browser = None
    try:
        seekd.import_arena(args.data)
        browser = Browser(args.chromium, work)
        browser.size(390, 844, True)
        base = seekd.base
        browser.go(base + "/#/token")
        browser.wait("document.getElementById('token') !== null", 10, "the token form")
        browser.js(f"document.getElementById('token').value = {json.dumps(seekd.tokens['operator'])}")
        browser.js("document.getElementById('save-token').click()")
        browser.wait("document.getElementById('find') !== null", 20, "the home view")
        check(browser.js("localStorage.getItem('seekd.token') !== null"),
              "the app keeps the token in the browser's storage")
        if args.screenshots:
            browser.screenshot(os.path.join(args.screenshots, "web-home-phone.png"))

        find_glasses(browser, base)
        search = browser.wait("location.hash.startsWith('#/search/') && location.hash.slice(9)",
                              20, "the search view after Start")
        browser.wait(f"{FEED}.length >= 3", 60, "three events on the page")
        before = browser.js(FEED)
        browser.send("Page.reload")
        browser.wait("document.getElementById('finished') !== null", 120, "the FINISHED event")
        feed = browser.js(FEED)
        check(len(feed) == len(set(feed)), f"after a reload mid-search no event is shown twice "
                                           f"({len(before)} before, {len(feed)} after)")
        check(set(before) <= set(feed), "the reloaded page has every event the first one had")
        check(browser.js("document.getElementById('finished').textContent")
              .startswith("Done: everything was found"), "the page says the search succeeded")
        check("Found the glasses on the side table" in browser.js("document.body.innerText"),
              "the result names the object and the place")
        drawn = browser.js("document.querySelector('canvas.map').dataset.robots")
        check(drawn == "sim-1,sim-2", f"the map draws both robots of the search: {drawn!r}")
        said = browser.js("[...document.querySelectorAll('#feed li')].map(li => li.textContent)"
                          ".join('\\n')")
        check("sim-1: " in said and "sim-2: " in said, "the feed says which robot did what")
        browser.wait("(document.getElementById('photo-glasses') || {}).naturalWidth > 0", 20,
                     "the detection photo")
        check(True, "the page shows the detection photo")
        if args.screenshots:
            browser.screenshot(os.path.join(args.screenshots, "web-found-phone.png"))
            browser.size(1280, 900, False)
            browser.go(base + "/#/search/" + search)
            browser.wait("(document.getElementById('photo-glasses') || {}).naturalWidth > 0",
                         30, "the photo on the desktop page")
            browser.screenshot(os.path.join(args.screenshots, "web-found-desktop.png"))
            browser.size(390, 844, True)
        measure(browser, seekd, search, base)

        stored = len(seekd.call("SearchService/ListSearches", {}, "viewer")["searches"])
        browser.js(f"localStorage.setItem('seekd.token', {json.dumps(seekd.tokens['viewer'])})")
        find_glasses(browser, base)
        seen = browser.wait("(document.getElementById('seen-glasses') || {}).textContent", 20,
                            "the last sighting in the Find view")
        check(seen.startswith("Last seen on the side table"),
              f"before a search the app says where the glasses were last seen: {seen!r}")
        text = browser.wait("document.querySelector('.message.error') && "
                            "document.querySelector('.message.error').textContent", 20,
                            "the viewer's refusal")
        check("may watch searches but not start" in text, f"a viewer token cannot start: {text!r}")
        searches = seekd.call("SearchService/ListSearches", {}, "viewer")["searches"]
        check(len(searches) == stored, "the refused start stored nothing")
    finally:
        if browser:
            browser.stop()
        seekd.stop()


def measure(browser, seekd, search, base):
    """Event stored (its time) to rendered (the list item's data-rendered-at), over the search."""
    browser.go(base + "/#/search/" + search)
    rendered = browser.wait(
        "document.getElementById('finished') && Object.fromEntries([...document.querySelectorAll"
        "('#feed li')].map(li => [li.dataset.sequence, Number(li.dataset.renderedAt)]))",
        30, "the search's page")
    sizes = browser.js("performance.getEntriesByType('navigation').concat(performance"
                       ".getEntriesByType('resource')).filter(e => !e.name.includes("
                       "'GetDetectionImage')).reduce((a, e) => a + e.transferSize, 0)")
    print(f"first load of the search page: {sizes / 1000:.1f} KB transferred (no photos)")
    check(0 < sizes < 200_000, "the page's first load is under 200 KB")
    # The live latency: a fresh search watched from its start.
    browser.go(base + "/#/")
    started = seekd.call("SearchService/StartSearch",
                         {"map": "arena", "targets": ["glasses"], "robot": "sim-1",
                          "stopWhenFound": True, "start": {"x": 8.5, "y": 6.5, "yaw": 3.14159}},
                         "operator")
    browser.go(base + "/#/search/" + started["id"])
    rendered = browser.wait(
        "document.getElementById('finished') && Object.fromEntries([...document.querySelectorAll"
        "('#feed li')].map(li => [li.dataset.sequence, Number(li.dataset.renderedAt)]))",
        120, "the second search's end")
    events = []
    request = urllib.request.Request(
        f"{base}/seekd.v1.SearchService/WatchSearch?id={started['id']}",
        headers={"Authorization": "Bearer " + seekd.tokens["viewer"]})
    for line in urllib.request.urlopen(request, timeout=30):
        if line.startswith(b"data: "):
            events.append(json.loads(line[6:]))
    lags = []
    for e in events:
        if e["sequence"] in rendered and e.get("time"):
            stored = parse_time(e["time"])
            lags.append(rendered[e["sequence"]] / 1000 - stored)
    lags.sort()
    check(len(lags) > 3, f"{len(lags)} events timed")
    if lags:
        p50 = lags[len(lags) // 2] * 1000
        p99 = lags[min(len(lags) - 1, int(len(lags) * 0.99))] * 1000
        print(f"event stored -> on the page: p50 {p50:.0f} ms, p99 {p99:.0f} ms "
              f"over {len(lags)} events of one search")


def parse_time(text):
    # RFC 3339 with Z, e.g. 2026-12-14T21:44:45.490573Z
    from datetime import datetime, timezone
    main, _, frac = text.rstrip("Z").partition(".")
    t = datetime.strptime(main, "%Y-%m-%dT%H:%M:%S").replace(tzinfo=timezone.utc).timestamp()
    return t + (float("0." + frac) if frac else 0.0)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--seekd", required=True)
    parser.add_argument("--data", required=True)
    parser.add_argument("--chromium", default=shutil.which("chromium") or "")
    parser.add_argument("--screenshots", default="")
    args = parser.parse_args()
    if not args.chromium:
        print("SKIPPED: no chromium (apt-get install chromium)")
        return 77
    if websocket is None:
        print("SKIPPED: no python3-websocket (apt-get install python3-websocket)")
        return 77
    work = tempfile.mkdtemp(prefix="seekd-browser-")
    try:
        run(args, work)
    except (TimeoutError, RuntimeError) as e:
        check(False, str(e))
        with open(os.path.join(work, "seekd.log")) as f:
            print("".join(f.readlines()[-20:]))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print(f"browser test: {'FAILED' if FAILURES else 'passed'}")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
