"""A one-line text progress bar for the server's progress events (the CLI's, on stderr)."""
import sys

# The stages of the dupin method in the order the server runs them (tpi: validate, tpi, measure).
STAGES = ("validate", "features", "curvature", "metric", "curvature_shape", "field", "param", "extract", "reshape",
          "planarize", "measure")


def describe(event):
    """The line shown for one event: "stage 40%", "queued: 2 jobs ahead", "retrying in 1.5 s
    (HTTP 503)", or None for events that change nothing (keep-alive)."""
    kind = event.get("event")
    if kind == "stage":
        return "{} {}".format(event.get("stage", "?"), "100%" if event.get("status") == "done" else "0%")
    if kind == "progress":
        return "{} {:.0f}%".format(event.get("stage", "?"), 100 * float(event.get("fraction", 0)))
    if kind == "queued":
        return "queued: waiting for a worker ({} busy, {} queued)".format(
            event.get("workers_busy", "?"), event.get("queue_depth", "?"))
    if kind == "retry":
        why = "HTTP {}".format(event["status"]) if event.get("status") else "connection refused"
        return "server busy ({}): retry {} in {:.1f} s".format(why, event.get("attempt", "?"), event.get("wait", 0))
    return None


class ProgressBar:
    """callback(event): redraws `dupin: [#####---] planarize 40%` in place on a terminal, or
    writes one line per stage start, wait and retry elsewhere (a log gets no carriage returns)."""

    def __init__(self, stream=None, width=24):
        self.stream = stream or sys.stderr
        self.width = width
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.shown = False

    def __call__(self, event):
        text = describe(event)
        if text is None:
            return
        kind = event.get("event")
        fraction = 1.0 if event.get("status") == "done" else float(event.get("fraction", 0))
        if kind in ("stage", "progress"):
            filled = int(round(self.width * fraction))
            text = "[{}{}] {}".format("#" * filled, "-" * (self.width - filled), text)
        if self.tty:
            self.stream.write("\r\033[Kdupin: " + text)
            self.shown = True
        elif kind in ("queued", "retry"):
            self.stream.write("dupin: " + text + "\n")
        elif kind == "stage" and event.get("status") == "start":
            self.stream.write("dupin: {}...\n".format(event.get("stage", "?")))
        self.stream.flush()

    def close(self):
        """Ends the bar's line (call once the request is over, whatever its outcome)."""
        if self.shown:
            self.stream.write("\n")
            self.stream.flush()
            self.shown = False
