"""The studio's REST API, read with the standard library: a demonstration,
its streams, its labels and its glove view."""

from __future__ import annotations

import json
import urllib.error
import urllib.parse
import urllib.request


class StudioError(RuntimeError):
    """The studio answered with an error (its problem's detail)."""


class Studio:
    def __init__(self, base_url: str, token: str | None = None) -> None:
        self.base = base_url.rstrip("/") + "/api/v1"
        self.token = token

    def get(self, path: str, **query: object) -> dict:
        url = self.base + path
        if query:
            url += "?" + urllib.parse.urlencode({k: v for k, v in query.items() if v is not None})
        request = urllib.request.Request(url, headers={"Accept": "application/json"})
        if self.token:
            request.add_header("Authorization", f"Bearer {self.token}")
        try:
            with urllib.request.urlopen(request, timeout=30) as response:
                return json.load(response)
        except urllib.error.HTTPError as e:
            try:
                detail = json.load(e).get("detail", e.reason)
            except ValueError:
                detail = e.reason
            raise StudioError(f"GET {path}: {e.code} {detail}") from None

    def demonstration(self, demo_id: str) -> dict:
        return self.get(f"/demonstrations/{urllib.parse.quote(demo_id)}")

    def stream(self, demo_id: str, name: str) -> dict:
        return self.get(f"/demonstrations/{urllib.parse.quote(demo_id)}/streams/{urllib.parse.quote(name)}")

    def glove(self, demo_id: str, rate_hz: float = 20.0) -> dict:
        return self.get(f"/demonstrations/{urllib.parse.quote(demo_id)}/glove", rate_hz=rate_hz)

    def labels(self, demo_id: str) -> list[dict]:
        """Every label of the demonstration, page by page."""
        out: list[dict] = []
        cursor = None
        while True:
            page = self.get(f"/demonstrations/{urllib.parse.quote(demo_id)}/labels", limit=500, cursor=cursor)
            out.extend(page["items"])
            cursor = page.get("next_cursor")
            if not cursor:
                return out
