"""What the browser tests share: the built book's place, Debian's Chromium and its offline flags,
a quiet local HTTP server, and the skip (or, with ``TWOPORT_REQUIRE_BOOK=1``, the failure) when
the book is not built or there is no browser."""

from __future__ import annotations

import http.server
import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
HTML = ROOT / "_build" / "html"
CHROMIUM = os.environ.get("TWOPORT_CHROMIUM", "/usr/bin/chromium")
REQUIRE = os.environ.get("TWOPORT_REQUIRE_BOOK") == "1"

#: Chromium flags: headless, no sandbox (CI runs as root), and no traffic of its own.
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-quic",
    "--no-first-run",
    "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1",
]


def missing_reason(page: str = "book/intro.html"):
    """Why the browser tests cannot run (no build of ``page``, no Chromium, no Playwright)."""
    if not (HTML / page).exists():
        return f"{page} not built: run `make book` first (or `make check-book`)"
    if not Path(CHROMIUM).exists():
        return f"no Chromium at {CHROMIUM} (apt-get install chromium; .ci/run does)"
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:  # pragma: no cover - pinned in requirements.txt
        return "playwright is not installed"
    return None


def skip_unless_ready(page: str = "book/intro.html"):
    """Skip the calling test module when it cannot run; fail instead under TWOPORT_REQUIRE_BOOK=1
    (CI), so that CI cannot pass without looking."""
    reason = missing_reason(page)
    if reason is not None:
        if REQUIRE:
            raise RuntimeError(f"TWOPORT_REQUIRE_BOOK=1 but {reason}")
        pytest.skip(reason, allow_module_level=True)


class QuietHandler(http.server.SimpleHTTPRequestHandler):
    """The book's files on 127.0.0.1, without a log line per request in pytest's output."""

    def log_message(self, *args):
        pass
