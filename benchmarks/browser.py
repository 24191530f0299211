"""A headless Chromium driven over the DevTools protocol on a pipe: open a page, time it, read it, photograph it.

Used to check and time the HTML reports of :mod:`truckdrone.routing.html_report`
in a real browser.  Chromium's ``--remote-debugging-pipe`` reads protocol
commands on file descriptor 3 and writes replies and events on descriptor 4,
one JSON message per NUL-terminated record, so no websocket client and no
driver binary are needed.  The browser runs with a fresh profile folder and
with background networking, component updates, sync and QUIC off; with
``offline=True`` its page has no network at all (DevTools' offline network
emulation: every request but those for local files fails, as on a machine
without a connection).

The browser is ``$TRUCKDRONE_CHROMIUM`` or the first of ``chromium``,
``chromium-browser``, ``google-chrome`` on the ``PATH`` (:func:`find_chromium`).
"""

from __future__ import annotations

import base64
import json
import os
import select
import shutil
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from truckdrone.instances.atomic import write_bytes_atomic

FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-dev-shm-usage", "--hide-scrollbars", "--mute-audio")
"""Command-line flags of every browser started here (the profile folder and the pipe are added)."""

NAMES = ("chromium", "chromium-browser", "google-chrome")


class BrowserError(RuntimeError):
    """The browser could not be started, died, or did not answer in time."""


def find_chromium() -> str | None:
    """Path of the browser: ``$TRUCKDRONE_CHROMIUM``, else the first of :data:`NAMES` on the PATH; None if none."""
    given = os.environ.get("TRUCKDRONE_CHROMIUM")
    if given:
        return given if Path(given).is_file() else None
    for name in NAMES:
        found = shutil.which(name)
        if found:
            return found
    return None


@dataclass(frozen=True)
class PageLoad:
    """What happened while a page opened.

    Attributes
    ----------
    url : str
    render_ms : float
        From the start of the navigation to the second animation frame after
        the load event, i.e. until the page's scripts ran and it was painted [ms].
    errors : tuple of str
        Uncaught JavaScript exceptions, ``console.error`` messages and
        error-level log entries other than the browser's notes on failed
        loads, in order.
    requests : tuple of str
        URL of every request the page made (the page itself included).
    failed : tuple of str
        ``"URL: reason"`` of every request that failed (e.g. a missing file,
        or ``net::ERR_INTERNET_DISCONNECTED`` offline), in order.
    """

    url: str
    render_ms: float
    errors: tuple[str, ...]
    requests: tuple[str, ...]
    failed: tuple[str, ...]


class Chromium:
    """One headless browser with one page; use as a context manager.

    Parameters
    ----------
    executable : str, optional
        Default :func:`find_chromium`.
    width_px, height_px : int
        Viewport size [CSS px].
    timeout_s : float
        Longest wait for any reply or for a page to load [s].
    offline : bool
        Cut the page off every network (local files still load).
    """

    def __init__(self, executable: str | None = None, width_px: int = 1280, height_px: int = 900,
                 timeout_s: float = 60.0, offline: bool = False):
        self.executable = executable or find_chromium()
        if self.executable is None:
            raise BrowserError("no Chromium found (install chromium or set TRUCKDRONE_CHROMIUM)")
        self.width_px, self.height_px, self.timeout_s = width_px, height_px, timeout_s
        self._profile = tempfile.mkdtemp(prefix="truckdrone-chromium-")
        self._next_id = 0
        self._buffer = b""
        self._events: list[dict] = []
        self._closed = False
        commands_r, self._commands_w = os.pipe()
        self._replies_r, replies_w = os.pipe()

        def on_fds_3_and_4():
            a, b = os.dup(commands_r), os.dup(replies_w)
            os.dup2(a, 3)
            os.dup2(b, 4)

        try:
            self._process = subprocess.Popen(
                [self.executable, *FLAGS, f"--user-data-dir={self._profile}", "--remote-debugging-pipe",
                 f"--window-size={width_px},{height_px}", "about:blank"],
                pass_fds=(3, 4), preexec_fn=on_fds_3_and_4, stdin=subprocess.DEVNULL,
                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        except OSError as exc:
            shutil.rmtree(self._profile, ignore_errors=True)
            os.close(self._commands_w)
            os.close(self._replies_r)
            raise BrowserError(f"cannot start {self.executable}: {exc}") from None
        finally:
            os.close(commands_r)
            os.close(replies_w)
        try:
            target = self._call("Target.createTarget", {"url": "about:blank"})["targetId"]
            self._session = self._call("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
            for domain in ("Page", "Runtime", "Log", "Network", "Performance"):
                self.call(f"{domain}.enable")
            if offline:
                self.call("Network.emulateNetworkConditions", {"offline": True, "latency": 0,
                                                               "downloadThroughput": -1, "uploadThroughput": -1})
            self._viewport(height_px)
        except BaseException:
            self.close()
            raise

    # --- protocol ---------------------------------------------------------------------------------
    def _send(self, method: str, params: dict | None, session: str | None) -> int:
        self._next_id += 1
        message = {"id": self._next_id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        try:
            os.write(self._commands_w, json.dumps(message).encode() + b"\0")
        except BrokenPipeError:
            raise BrowserError("the browser closed its pipe") from None
        return self._next_id

    def _receive(self, deadline: float) -> dict:
        while b"\0" not in self._buffer:
            left = deadline - time.monotonic()
            if left <= 0:
                raise BrowserError(f"no answer from the browser within {self.timeout_s} s")
            ready, _, _ = select.select([self._replies_r], [], [], left)
            if not ready:
                continue
            chunk = os.read(self._replies_r, 1 << 20)
            if not chunk:
                raise BrowserError("the browser exited")
            self._buffer += chunk
        message, _, self._buffer = self._buffer.partition(b"\0")
        return json.loads(message)

    def _call(self, method: str, params: dict | None = None, session: str | None = None) -> dict:
        ident = self._send(method, params, session)
        deadline = time.monotonic() + self.timeout_s
        while True:
            message = self._receive(deadline)
            if message.get("id") == ident:
                if "error" in message:
                    raise BrowserError(f"{method}: {message['error'].get('message')}")
                return message.get("result", {})
            if "method" in message:
                self._events.append(message)

    def call(self, method: str, params: dict | None = None) -> dict:
        """Send one protocol command to the page and return its result."""
        return self._call(method, params, self._session)

    def _wait_event(self, method: str) -> dict:
        deadline = time.monotonic() + self.timeout_s
        while True:
            for k, event in enumerate(self._events):
                if event["method"] == method:
                    return self._events.pop(k)
            message = self._receive(deadline)
            if "method" in message:
                self._events.append(message)

    def _viewport(self, height_px: int) -> None:
        self.call("Emulation.setDeviceMetricsOverride", {"width": self.width_px, "height": int(height_px),
                                                         "deviceScaleFactor": 1, "mobile": False})

    # --- what a test or a benchmark asks -----------------------------------------------------------
    def open(self, path) -> PageLoad:
        """Load a local file and wait until it has been painted; see :class:`PageLoad`."""
        url = Path(path).resolve().as_uri()
        self._events.clear()
        self._viewport(self.height_px)
        self.call("Page.navigate", {"url": url})
        self._wait_event("Page.loadEventFired")
        render_ms = self.evaluate("new Promise(r => requestAnimationFrame(() => requestAnimationFrame("
                                  "() => r(performance.now()))))")
        errors, requests, failed, urls = [], [], [], {}
        for event in self._events:
            method, params = event["method"], event.get("params", {})
            if method == "Runtime.exceptionThrown":
                details = params.get("exceptionDetails", {})
                errors.append(details.get("exception", {}).get("description") or details.get("text", "exception"))
            elif method == "Runtime.consoleAPICalled" and params.get("type") == "error":
                errors.append(" ".join(str(a.get("value", a.get("description", ""))) for a in params.get("args", [])))
            elif method == "Log.entryAdded" and params.get("entry", {}).get("level") == "error":
                if params["entry"].get("source") != "network":  # a failed load: listed in ``failed``
                    errors.append(params["entry"].get("text", ""))
            elif method == "Network.requestWillBeSent":
                urls[params.get("requestId")] = params.get("request", {}).get("url", "")
                requests.append(urls[params.get("requestId")])
            elif method == "Network.loadingFailed":
                failed.append(f"{urls.get(params.get('requestId'), '?')}: {params.get('errorText', 'failed')}")
        return PageLoad(url, float(render_ms), tuple(errors), tuple(requests), tuple(failed))

    def evaluate(self, expression: str):
        """The value of a JavaScript expression in the page (promises are awaited)."""
        result = self.call("Runtime.evaluate", {"expression": expression, "awaitPromise": True,
                                                "returnByValue": True})
        if "exceptionDetails" in result:
            details = result["exceptionDetails"]
            raise BrowserError(f"JavaScript error: {details.get('exception', {}).get('description') or details.get('text')}")
        return result.get("result", {}).get("value")

    def metrics(self) -> dict[str, float]:
        """The page's performance counters (``Performance.getMetrics``), e.g. ``ProcessTime``: CPU time of
        the page's renderer process [s], ``ScriptDuration`` [s], ``Nodes``."""
        return {m["name"]: float(m["value"]) for m in self.call("Performance.getMetrics")["metrics"]}

    def screenshot(self, path, full_page: bool = True, max_height_px: int = 16000) -> Path:
        """A PNG of the page (the whole page, up to ``max_height_px``, or the viewport)."""
        if full_page:
            size = self.call("Page.getLayoutMetrics").get("cssContentSize", {})
            self._viewport(min(max(int(size.get("height", self.height_px)), self.height_px), max_height_px))
        data = self.call("Page.captureScreenshot", {"format": "png"})["data"]
        if full_page:
            self._viewport(self.height_px)
        path = Path(path)
        write_bytes_atomic(path, base64.b64decode(data))
        return path

    def close(self) -> None:
        """End the browser and remove its profile folder (a second call does nothing)."""
        if self._closed:
            return
        self._closed = True
        process = self._process
        if process.poll() is None:
            try:
                self._send("Browser.close", None, None)
                process.wait(timeout=5)
            except (BrowserError, OSError, subprocess.TimeoutExpired):
                process.kill()
                process.wait()
        os.close(self._commands_w)
        os.close(self._replies_r)
        shutil.rmtree(self._profile, ignore_errors=True)

    def __enter__(self) -> "Chromium":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
