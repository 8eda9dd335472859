"""Check the built documentation site as a reader meets it.

    python tools/check_docs_html.py docs/_build/html [--screenshot out.png]

1. Every page's <img> links resolve to image files that exist and decode
   (PNG/JPEG signature and, with Pillow, a real decode of a non-blank image).
2. Every page shows as many images as its source has figures (plot directives).
3. Headless Chromium (Debian's ``chromium``) renders the conventions page to a
   screenshot, which must be a real, non-uniform picture.

Exits non-zero with one line per problem. Network access is not needed.
"""

from __future__ import annotations

import argparse
import html.parser
import pathlib
import shutil
import subprocess
import sys
import tempfile
import urllib.parse


class _Images(html.parser.HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.srcs: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        if tag == "img":
            src = dict(attrs).get("src")
            self.srcs.append(src or "")


def _image_ok(path: pathlib.Path) -> str | None:
    if not path.is_file():
        return "missing"
    data = path.read_bytes()
    if path.suffix.lower() == ".svg":
        return None if b"<svg" in data[:2000] else "not an SVG"
    if not (data.startswith(b"\x89PNG\r\n\x1a\n") or data.startswith(b"\xff\xd8")):
        return "not a PNG or JPEG"
    try:
        from PIL import Image
    except ImportError:
        return None
    with Image.open(path) as im:
        im.load()
        lo, hi = im.convert("L").getextrema()
        if lo == hi:
            return "a blank image"
    return None


def check(site: pathlib.Path, source: pathlib.Path,
          screenshot: pathlib.Path | None) -> list[str]:
    problems = []
    pages = sorted(site.rglob("*.html"))
    if not pages:
        return [f"{site}: no HTML pages (was the site built?)"]
    counts = {}
    for page in pages:
        p = _Images()
        p.feed(page.read_text(errors="replace"))
        counts[page.relative_to(site).as_posix()] = len(p.srcs)
        for src in p.srcs:
            if src.startswith(("http:", "https:", "//")):
                problems.append(f"{page}: remote image {src} (the site must work offline)")
                continue
            if src.startswith("data:"):
                continue
            target = (page.parent / urllib.parse.unquote(src.split("#")[0])).resolve()
            bad = _image_ok(target)
            if bad:
                problems.append(f"{page}: broken image link {src} ({bad})")
    # every figure of a page's source (a plot directive) is an image on the built page
    for rst in sorted(source.glob("*.rst")):
        want = rst.read_text().count(".. plot::")
        got = counts.get(rst.stem + ".html", 0)
        if got < want:
            problems.append(f"{rst.stem}.html: {got} images for the {want} figures of {rst.name}")
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if browser is None:
        problems.append("chromium not found (Debian: apt-get install chromium)")
        return problems
    out = screenshot or pathlib.Path(tempfile.mkdtemp()) / "conventions.png"
    cmd = [browser, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
           "--window-size=1200,3000", f"--screenshot={out}",
           (site / "conventions.html").resolve().as_uri()]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    bad = _image_ok(out)
    if r.returncode != 0 or bad:
        problems.append(f"chromium screenshot of conventions.html failed ({bad or r.returncode}):"
                        f" {r.stderr.strip().splitlines()[-1:] }")
    else:
        print(f"check_docs_html: {len(pages)} pages, {sum(counts.values())} images, "
              f"screenshot {out}")
    return problems


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("site", type=pathlib.Path)
    ap.add_argument("--source", type=pathlib.Path, default=None,
                    help="the docs sources (default: two levels above SITE)")
    ap.add_argument("--screenshot", type=pathlib.Path, default=None)
    a = ap.parse_args(argv)
    problems = check(a.site, a.source or a.site.resolve().parents[1], a.screenshot)
    for p in problems:
        print(f"check_docs_html: {p}", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
