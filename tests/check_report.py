#!/usr/bin/python3
"""Checks of a study report (studies/report.py, `cdem report`): given a report folder, or a study
folder (collected, `cdem stats` run) to write the report of first, it checks that

(a) index.html exists and parses (html.parser);
(b) every local reference in it (img src, a href, link href) names an existing file inside the
    report folder;
(c) every file under figures/ is a valid image: a PNG has the 8-byte signature, an IHDR chunk
    first (length 13, CRC right) with width and height > 0, and matplotlib reads it into a
    non-empty array; an SVG parses as XML with an <svg> root;
(d) the report lists a figure of each kind (histogram, ecdf, outcomes, convergence, damage_map,
    crack_pattern, envelope), and every figure it lists is present.

Usage: tests/check_report.py DIR [--cdem CDEM] [--output REPORT_DIR] [--keep]
Exit status 0 when all hold, 1 with a message per failure otherwise, 2 on bad usage."""
import argparse
import html.parser
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import urllib.parse
import xml.etree.ElementTree as ElementTree
import zlib

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
REQUIRED_KINDS = ("histogram", "ecdf", "outcomes", "convergence", "damage_map",
                  "crack_pattern", "envelope")
HERE = os.path.dirname(os.path.abspath(__file__))
REPORT_SCRIPT = os.path.join(os.path.dirname(HERE), "studies", "report.py")


class Page(html.parser.HTMLParser):
    """Collects the local references and the figures (<figure data-kind> and their <img>)."""

    def __init__(self):
        super().__init__()
        self.references = []  # (tag, attribute, value)
        self.figures = []     # (kind, [img src])
        self.tags = 0
        self._figure = None

    def handle_starttag(self, tag, attrs):
        self.tags += 1
        attrs = dict(attrs)
        for t, a in (("img", "src"), ("a", "href"), ("link", "href"), ("script", "src"),
                     ("source", "src")):
            if tag == t and attrs.get(a) is not None:
                self.references.append((t, a, attrs[a]))
        if tag == "figure":
            self._figure = (attrs.get("data-kind") or "", [])
            self.figures.append(self._figure)
        if tag == "img" and self._figure is not None and attrs.get("src"):
            self._figure[1].append(attrs["src"])

    def handle_endtag(self, tag):
        if tag == "figure":
            self._figure = None


def local_path(value):
    """The path a reference names inside the report, or None for a remote or in-page one."""
    parsed = urllib.parse.urlsplit(value)
    if parsed.scheme or parsed.netloc or value.startswith("#") or not parsed.path:
        return None
    return urllib.parse.unquote(parsed.path)


def check_png(path):
    """Problems of a PNG file (an empty list when it is valid)."""
    with open(path, "rb") as f:
        head = f.read(33)
    if head[:8] != PNG_SIGNATURE:
        return ["no PNG signature"]
    if len(head) < 33:
        return ["truncated before the end of IHDR"]
    length, kind = struct.unpack(">I4s", head[8:16])
    if kind != b"IHDR" or length != 13:
        return [f"first chunk is {kind!r} of length {length}, not IHDR of 13"]
    width, height = struct.unpack(">II", head[16:24])
    problems = []
    if width == 0 or height == 0:
        problems.append(f"IHDR size {width} x {height}")
    crc, = struct.unpack(">I", head[29:33])
    if zlib.crc32(head[12:29]) & 0xFFFFFFFF != crc:
        problems.append("IHDR CRC mismatch")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.image
        image = matplotlib.image.imread(path)
        if image.size == 0 or image.shape[0] != height or image.shape[1] != width:
            problems.append(f"matplotlib reads {image.shape}, IHDR says {height} x {width}")
    except Exception as e:  # any failure to decode is the finding
        problems.append(f"matplotlib cannot read it: {e}")
    return problems


def check_svg(path):
    try:
        root = ElementTree.parse(path).getroot()
    except (ElementTree.ParseError, OSError) as e:
        return [f"not XML: {e}"]
    if root.tag.split("}")[-1] != "svg":
        return [f"root element <{root.tag}>, not <svg>"]
    return []


def check_report(report):
    """Every failure found in the report folder, as messages."""
    failures = []
    index = os.path.join(report, "index.html")
    if not os.path.isfile(index):
        return [f"{index} does not exist"]
    page = Page()
    try:
        with open(index, encoding="utf-8") as f:
            text = f.read()
        page.feed(text)
        page.close()
    except (UnicodeDecodeError, OSError, AssertionError) as e:
        return [f"{index} cannot be parsed: {e}"]
    if page.tags == 0 or "<html" not in text.lower():
        failures.append(f"{index} holds no HTML")
    root = os.path.realpath(report)
    for tag, attr, value in page.references:
        path = local_path(value)
        if path is None:
            continue
        target = os.path.realpath(os.path.join(root, path))
        if os.path.commonpath([root, target]) != root:
            failures.append(f"<{tag} {attr}=\"{value}\"> points outside {report}")
        elif not os.path.isfile(target):
            failures.append(f"<{tag} {attr}=\"{value}\"> names a missing file")
    figures_dir = os.path.join(report, "figures")
    if not os.path.isdir(figures_dir):
        failures.append(f"{figures_dir} does not exist")
    else:
        for name in sorted(os.listdir(figures_dir)):
            path = os.path.join(figures_dir, name)
            if name.lower().endswith(".png"):
                problems = check_png(path)
            elif name.lower().endswith(".svg"):
                problems = check_svg(path)
            else:
                problems = ["neither PNG nor SVG"]
            failures += [f"figures/{name}: {p}" for p in problems]
    kinds = {}
    for kind, images in page.figures:
        if not images:
            failures.append(f"a figure of kind '{kind}' has no <img>")
        for src in images:
            path = local_path(src)
            if path is None or not os.path.isfile(os.path.join(report, path)):
                failures.append(f"figure '{kind}' lists {src}, which is not in {report}")
            else:
                kinds.setdefault(kind, []).append(src)
    for kind in REQUIRED_KINDS:
        if kind not in kinds:
            failures.append(f"no figure of kind '{kind}' in {index}")
    return failures


def write_report(study, report, cdem):
    """Runs the report of a study folder; failures as messages (the output's last line must be
    the path of index.html)."""
    if cdem:
        cmd = [cdem, "report", study, "-o", report]
    else:
        cmd = [sys.executable, REPORT_SCRIPT, study, "-o", report]
    print("$", " ".join(cmd), flush=True)
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        return [f"exit status {p.returncode}: {' '.join(cmd)}\n{p.stdout}{p.stderr}"]
    lines = p.stdout.strip().splitlines()
    index = os.path.join(report, "index.html")
    if not lines or os.path.realpath(lines[-1].strip()) != os.path.realpath(index):
        return [f"last line of the output is {lines[-1] if lines else '(none)'!r}, "
                f"not the path of {index}"]
    return []


def main():
    parser = argparse.ArgumentParser(
        description="Checks a study report: index.html parses, its local references exist "
                    "inside the report folder, every figure file is a valid PNG/SVG and each "
                    "kind of figure is there. Exit 0 when all hold, 1 otherwise.")
    parser.add_argument("folder", metavar="DIR",
                        help="a report folder (holding index.html), or a study folder (holding "
                             "study.h5 after `cdem stats`) whose report is written first")
    parser.add_argument("--cdem", metavar="CDEM",
                        help="write the report with `CDEM report` (default: studies/report.py)")
    parser.add_argument("--output", metavar="REPORT_DIR",
                        help="where to write a study folder's report (default: a temporary "
                             "folder, removed afterwards unless --keep)")
    parser.add_argument("--keep", action="store_true", help="keep the temporary report")
    args = parser.parse_args()
    folder = args.folder
    temporary = None
    failures = []
    if os.path.isfile(os.path.join(folder, "index.html")):
        report = folder
    elif os.path.isfile(os.path.join(folder, "study.h5")):
        if args.output:
            report = args.output
        else:
            temporary = tempfile.mkdtemp(prefix="cdem-report-")
            report = temporary
        failures = write_report(folder, report, args.cdem)
    else:
        print(f"error: {folder} holds neither index.html nor study.h5", file=sys.stderr)
        return 2
    if not failures:
        failures = check_report(report)
    for message in failures:
        print("FAIL:", message)
    if not failures:
        print(f"OK: {os.path.join(report, 'index.html')}")
    if temporary and not args.keep:
        shutil.rmtree(temporary, ignore_errors=True)
    elif temporary:
        print(f"kept {report}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
