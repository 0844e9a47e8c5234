#!/usr/bin/python3
"""Checks of a study report (studies/report.py, `cdem report`): given a report folder, or a study
folder (collected, `cdem stats` run) to write the report of first, it checks that

(a) index.html exists and parses (html.parser), holds no <script> and references nothing
    remote;
(b) every local reference in it (img src, a href, link href) names an existing file inside the
    report folder;
(c) every file under figures/ is a valid image: a PNG has the 8-byte signature, an IHDR chunk
    first (length 13, CRC right) with width and height > 0, and matplotlib reads it into a
    non-empty array; an SVG parses as XML with an <svg> root;
(d) the report lists a figure of each kind (REQUIRED_KINDS, the cross-check pairs when
    stats.json has a cross-check, and the two-factor plot when
    stats.json has a two-factor grid), and every figure it lists is present;
(e) it has the summary and the glossary sections, and the cross_check and precision sections
    exactly when stats.json has those keys (not null);
(f) every number cited (<span class="num" data-json="/pointer" data-scale data-format>) is
    stats.json's: the text is format(value × scale, format), '—' for null; every flag
    (<span class="flag">) shows the text of its boolean; the summary cites each cell's mean
    initiation stress and interface-first count when the cell has them;
(g) the glossary (<dt data-term>) defines every quantity and proportion a figure, a table or a
    cited number shows;
(h) every <table> sits in a <div class="scroll">, whose CSS scrolls sideways
    (overflow-x:auto), and images scale to the window (max-width:100%).

Usage: tests/check_report.py DIR [--cdem CDEM] [--output REPORT_DIR] [--keep]
Exit status 0 when all hold, 1 with a message per failure otherwise, 2 on bad usage."""
import argparse
import html.parser
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import urllib.parse
import xml.etree.ElementTree as ElementTree
import zlib

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
REQUIRED_KINDS = ("histogram", "ecdf", "proportions", "competition", "crack_path_fibres",
                  "initiation_angle", "convergence", "damage_map", "crack_pattern", "envelope",
                  "rose")
GRID_KINDS = ("two_factor",)  # when stats.json's two_factor is not null
CROSS_CHECK_KINDS = ("cross_check",)  # when stats.json's cross_check is not null
OPTIONAL_SECTIONS = ("cross_check", "precision")  # present exactly when the key is not null
HERE = os.path.dirname(os.path.abspath(__file__))
REPORT_SCRIPT = os.path.join(os.path.dirname(HERE), "studies", "report.py")
VOID = {"img", "meta", "br", "hr", "link", "input", "source", "wbr"}


class Page(html.parser.HTMLParser):
    """Collects the local references, the figures (<figure data-kind> and their <img>), the
    tables and whether a scrolling box holds them, the sections, the cited numbers and flags
    with the section they are in, the glossary's terms and the quantities figures and tables
    name."""

    def __init__(self):
        super().__init__()
        self.references = []  # (tag, attribute, value)
        self.figures = []     # (kind, [img src])
        self.tables = []      # the class of the element around each table
        self.sections = []
        self.cited = []       # [attrs, text, section]
        self.terms = set()    # glossary <dt data-term>
        self.named = set()    # data-quantities of figures and tables
        self.scripts = 0
        self.style = ""
        self.tags = 0
        self._stack = []      # (tag, attrs) of the open elements
        self._figure = None
        self._span = None

    def section(self):
        return next((a.get("id") for t, a in reversed(self._stack) if t == "section"), None)

    def handle_starttag(self, tag, attrs):
        self.tags += 1
        attrs = dict(attrs)
        for t, a in (("img", "src"), ("a", "href"), ("link", "href"), ("script", "src"),
                     ("source", "src")):
            if tag == t and attrs.get(a) is not None:
                self.references.append((t, a, attrs[a]))
        self.scripts += tag == "script"
        self.named.update((attrs.get("data-quantities") or "").split())
        if tag == "figure":
            self._figure = (attrs.get("data-kind") or "", [])
            self.figures.append(self._figure)
        if tag == "img" and self._figure is not None and attrs.get("src"):
            self._figure[1].append(attrs["src"])
        if tag == "table":
            self.tables.append(self._stack[-1][1].get("class", "") if self._stack else "")
        if tag == "section":
            self.sections.append(attrs.get("id"))
        if tag == "dt" and attrs.get("data-term") and self.section() == "glossary":
            self.terms.add(attrs["data-term"])
        if tag == "span" and attrs.get("class") in ("num", "flag"):
            self._span = [attrs, "", self.section()]
            self.cited.append(self._span)
        if tag not in VOID:
            self._stack.append((tag, attrs))

    def handle_endtag(self, tag):
        if tag == "figure":
            self._figure = None
        if tag == "span":
            self._span = None
        for k in range(len(self._stack) - 1, -1, -1):
            if self._stack[k][0] == tag:
                del self._stack[k:]
                break

    def handle_data(self, data):
        if self._span is not None:
            self._span[1] += data
        if self._stack and self._stack[-1][0] == "style":
            self.style += data


def resolve(doc, where):
    """The value a JSON pointer names in doc; KeyError when it names nothing."""
    v = doc
    for part in where.split("/")[1:]:
        part = part.replace("~1", "/").replace("~0", "~")
        if isinstance(v, list):
            v = v[int(part)]
        elif isinstance(v, dict):
            v = v[part]
        else:
            raise KeyError(where)
    return v


def check_cited(page, doc):
    """(f): every cited number and flag against stats.json."""
    failures = []
    for attrs, text, section in page.cited:
        where = attrs.get("data-json", "")
        try:
            value = resolve(doc, where)
        except (KeyError, IndexError, ValueError):
            failures.append(f"cited {where!r} names nothing in stats.json")
            continue
        if attrs.get("class") == "flag":
            expected = "—" if not isinstance(value, bool) else \
                attrs.get("data-true" if value else "data-false")
        elif value is None:
            expected = "—"
        else:
            scale = float(attrs["data-scale"]) if "data-scale" in attrs else None
            expected = format(value * scale if scale is not None else value,
                              attrs.get("data-format", ""))
        if text != expected:
            failures.append(f"cited {where} shows {text!r}, stats.json gives {expected!r}")
    summary = {a.get("data-json") for a, _, s in page.cited if s == "summary"}
    for i, cell in enumerate(doc.get("cases") or []):
        name = f"{cell['case']}/{cell['variant']}"
        if cell.get("cross_check_of"):
            continue  # a cross-check's companion: its own section
        if ((cell.get("quantities") or {}).get("initiation_stress") or {}).get("n"):
            if f"/cases/{i}/quantities/initiation_stress/mean" not in summary:
                failures.append(f"the summary does not cite {name}'s mean initiation stress")
        if ((cell.get("proportions") or {}).get("interface_first") or {}).get("n"):
            if f"/cases/{i}/proportions/interface_first/k" not in summary:
                failures.append(f"the summary does not cite {name}'s interface-first count")
    for j, _ in enumerate((doc.get("two_factor") or {}).get("switches_in_every_case") or []):
        if f"/two_factor/switches_in_every_case/{j}/holds" not in summary:
            failures.append("the summary does not say whether the variants switch the first "
                            "mechanism in every arrangement")
    return failures


def check_structure(page, doc):
    """(a), (e), (g), (h)."""
    failures = []
    if page.scripts:
        failures.append(f"{page.scripts} <script> element(s): the report is to run no script")
    for tag, attr, value in page.references:
        if urllib.parse.urlsplit(value).scheme not in ("", "file"):
            failures.append(f"<{tag} {attr}=\"{value}\"> is remote: the report opens offline")
    for section in ("summary", "glossary"):
        if section not in page.sections:
            failures.append(f"no <section id=\"{section}\">")
    for key in OPTIONAL_SECTIONS:
        wanted = doc.get(key) is not None
        if wanted != (key in page.sections):
            failures.append(f"section {key!r} {'missing' if wanted else 'present'} while "
                            f"stats.json's {key!r} is {'set' if wanted else 'absent or null'}")
    names = set(page.named)
    for attrs, _, _ in page.cited:
        m = re.match(r"/cases/\d+/(?:quantities|proportions)/([^/]+)/", attrs.get("data-json", ""))
        if m:
            names.add(m.group(1))
    for name in sorted(names - page.terms):
        failures.append(f"{name!r} is shown but the glossary does not define it")
    for k, around in enumerate(page.tables):
        if "scroll" not in around.split():
            failures.append(f"table {k + 1} is not inside a <div class=\"scroll\">")
    css = re.sub(r"\s+", "", page.style)
    if not re.search(r"\.scroll\{[^}]*overflow-x:auto", css):
        failures.append("the CSS does not make .scroll scroll sideways (overflow-x:auto)")
    if not re.search(r"img\{[^}]*max-width:100%", css):
        failures.append("the CSS does not scale images to the window (max-width:100%)")
    return failures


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


def check_files(page, report):
    """(b), (c): the local references and the figure files."""
    failures = []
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
        return failures + [f"{figures_dir} does not exist"]
    for name in sorted(os.listdir(figures_dir)):
        path = os.path.join(figures_dir, name)
        if name.lower().endswith(".png"):
            problems = check_png(path)
        elif name.lower().endswith(".svg"):
            problems = check_svg(path)
        else:
            problems = ["neither PNG nor SVG"]
        failures += [f"figures/{name}: {p}" for p in problems]
    return failures


def check_figures(page, report, doc, index):
    """(d): each figure's images exist; each required kind is there."""
    failures, kinds = [], set()
    for kind, images in page.figures:
        if not images:
            failures.append(f"a figure of kind '{kind}' has no <img>")
        for src in images:
            path = local_path(src)
            if path is None or not os.path.isfile(os.path.join(report, path)):
                failures.append(f"figure '{kind}' lists {src}, which is not in {report}")
            else:
                kinds.add(kind)
    required = REQUIRED_KINDS + (GRID_KINDS if doc.get("two_factor") else ()) + \
        (CROSS_CHECK_KINDS if doc.get("cross_check") else ())
    return failures + [f"no figure of kind '{k}' in {index}" for k in required if k not in kinds]


def check_report(report):
    """Every failure found in the report folder, as messages."""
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
    failures = [] if page.tags and "<html" in text.lower() else [f"{index} holds no HTML"]
    doc, failures_doc = stats_document(report)
    failures += failures_doc + check_files(page, report) + check_figures(page, report, doc, index)
    if doc:
        failures += check_structure(page, doc) + check_cited(page, doc)
    return failures


def stats_document(report):
    """data/stats.json of the report, which its cited numbers point into."""
    path = os.path.join(report, "data", "stats.json")
    try:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
    except (OSError, ValueError) as e:
        return {}, [f"{path} cannot be read: {e}"]
    return (doc, []) if isinstance(doc, dict) else ({}, [f"{path} is not an object"])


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
                    "inside the report folder, every figure file is a valid PNG/SVG, each "
                    "kind of figure is there, the cited numbers are stats.json's, the glossary "
                    "defines what is shown and tables scroll in their box. Exit 0 when all "
                    "hold, 1 otherwise.")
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
