"""Progress of a sweep: a tqdm bar when tqdm is installed (``tqdm.auto``: a
widget in Jupyter, a bar in a terminal), else one stderr line rewritten in
place. The extension calls ``bar(total, initial, desc)`` and then the bar's
``update(n)`` and ``close()`` from the thread that called ``Model.sweep``."""

import sys
import time


class _Line:
    """``sweep: 12/40 points, 3.1 s`` on stderr, rewritten at most 10 times a
    second, and a last line when closed."""

    def __init__(self, total, initial, desc, stream=None):
        self.total, self.n, self.desc = total, initial, desc
        self.stream = stream if stream is not None else sys.stderr
        self.t0 = time.monotonic()
        self.shown = 0.0
        self._draw(force=True)

    def _draw(self, force=False, end="\r"):
        now = time.monotonic()
        if not force and now - self.shown < 0.1:
            return
        self.shown = now
        self.stream.write(f"{self.desc}: {self.n}/{self.total} points, {now - self.t0:.1f} s{end}")
        self.stream.flush()

    def update(self, n):
        self.n += n
        self._draw(force=self.n >= self.total)

    def close(self):
        self._draw(force=True, end="\n")


def bar(total, initial, desc):
    """A progress bar over `total` points, `initial` of them done already."""
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return _Line(total, initial, desc)
    return tqdm(total=total, initial=initial, desc=desc, unit="point")
