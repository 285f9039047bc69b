"""`taskstudio-viser`: one studio demonstration in viser, with a time slider
and the label tiers at the time shown. Reads the studio's REST API only."""

from __future__ import annotations

import argparse
import bisect
import os
import sys
import time

import viser

from taskstudio_viser.scene import FlagRobot, GloveHand
from taskstudio_viser.studio import Studio, StudioError


def labels_at(labels: list[dict], ms: int) -> dict[str, str]:
    """Per tier, the value of the label spanning `ms` (labels in milliseconds only)."""
    out: dict[str, str] = {}
    for label in labels:
        if label.get("unit", "ms") == "ms" and label["start"] <= ms < label["end"]:
            out[label["tier"]] = label["value"]
    return out


def tiers_markdown(labels: list[dict], ms: int) -> str:
    now = labels_at(labels, ms)
    if not now:
        return f"**{ms / 1000:.2f} s** — no label here"
    rows = "\n".join(f"| {tier} | {value} |" for tier, value in sorted(now.items()))
    return f"**{ms / 1000:.2f} s**\n\n| tier | label |\n|---|---|\n{rows}"


def open_demonstration(studio: Studio, server: viser.ViserServer, demo_id: str) -> None:
    demo = studio.demonstration(demo_id)
    names = {s["name"] for s in demo.get("streams", [])}
    labels = studio.labels(demo_id)
    server.gui.add_markdown(f"### {demo['name']}")
    if "joints" in names:
        data = studio.stream(demo_id, "joints")
        robot = FlagRobot(server)
        times, values = data["t_ms"], data["values"]
        pose = lambda k: robot.show(values[k][:2])  # noqa: E731
    elif "glove_pose" in names:
        data = studio.glove(demo_id)
        hand = GloveHand(server, data["hand"])
        times = data["t_ms"]
        pose = hand.show
    else:
        raise StudioError(f"demonstration {demo_id} has neither a joints nor a glove_pose stream to show")
    if not times:
        raise StudioError(f"demonstration {demo_id}'s stream is empty")
    slider = server.gui.add_slider("Time (ms)", min=times[0], max=times[-1], step=1, initial_value=times[0])
    tiers = server.gui.add_markdown(tiers_markdown(labels, times[0]))

    @slider.on_update
    def _(_event) -> None:
        ms = int(slider.value)
        k = max(0, bisect.bisect_right(times, ms) - 1)
        pose(k)
        tiers.content = tiers_markdown(labels, ms)

    pose(0)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="taskstudio-viser", description=__doc__)
    parser.add_argument("--studio", default="http://127.0.0.1:8080", help="the studio's address")
    parser.add_argument("--demonstration", required=True, help="the demonstration's id")
    parser.add_argument("--token", default=os.environ.get("TASKSTUDIO_TOKEN"), help="an API token, when the studio has accounts")
    parser.add_argument("--host", default="127.0.0.1", help="where viser listens")
    parser.add_argument("--port", type=int, default=8081, help="viser's port")
    args = parser.parse_args(argv)
    studio = Studio(args.studio, args.token)
    server = viser.ViserServer(host=args.host, port=args.port, verbose=False)
    try:
        open_demonstration(studio, server, args.demonstration)
    except (StudioError, OSError) as e:
        print(f"taskstudio-viser: {e}", file=sys.stderr)
        server.stop()
        sys.exit(1)
    print(f"taskstudio-viser: showing demonstration {args.demonstration} at http://{args.host}:{args.port}", flush=True)
    try:
        while True:
            time.sleep(3600)
    except KeyboardInterrupt:
        server.stop()


if __name__ == "__main__":
    main()
